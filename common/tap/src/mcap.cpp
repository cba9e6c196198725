#include "pivot/tap/mcap.hpp"

#include <cstring>
#include <iterator>

namespace pivot::tap::mcap {
namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t { kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06, kDataEnd = 0x0f };

// All MCAP integers are little-endian.
template <class T> void put(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff);
}
void put_string(std::string& b, const std::string& s) {
  put<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}

class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  template <class T> T get() {
    need(sizeof(T));
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= std::uint64_t{p_[pos_ + i]} << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string bytes(std::size_t n) {
    need(n);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), n);
    pos_ += n;
    return s;
  }
  std::string string() { return bytes(get<std::uint32_t>()); }
  std::size_t left() const { return n_ - pos_; }
  std::size_t pos() const { return pos_; }
  const std::uint8_t* here() const { return p_ + pos_; }
  void skip(std::size_t n) { need(n); pos_ += n; }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > n_) throw Error("MCAP file truncated");
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

void read_records(Cursor& c, File& f, bool& footer_seen) {
  while (c.left() > 0) {
    if (c.left() >= 8 && std::memcmp(c.here(), kMagic, 8) == 0 && footer_seen) return;
    const auto op = c.get<std::uint8_t>();
    const auto len = c.get<std::uint64_t>();
    if (len > c.left()) throw Error("MCAP record of " + std::to_string(len) + " bytes runs past the end of the file");
    Cursor r(c.here(), static_cast<std::size_t>(len));
    c.skip(static_cast<std::size_t>(len));
    switch (op) {
      case kSchema: {
        Schema s;
        s.id = r.get<std::uint16_t>();
        s.name = r.string();
        s.encoding = r.string();
        s.data = r.string();
        f.schemas[s.id] = s;
        break;
      }
      case kChannel: {
        Channel ch;
        ch.id = r.get<std::uint16_t>();
        ch.schema_id = r.get<std::uint16_t>();
        ch.topic = r.string();
        ch.message_encoding = r.string();
        const auto map_len = r.get<std::uint32_t>();
        Cursor m(r.here(), map_len);
        r.skip(map_len);
        while (m.left() > 0) {
          std::string k = m.string();
          ch.metadata[k] = m.string();
        }
        f.channels[ch.id] = ch;
        break;
      }
      case kMessage: {
        Message msg;
        msg.channel_id = r.get<std::uint16_t>();
        msg.sequence = r.get<std::uint32_t>();
        msg.log_time = r.get<std::uint64_t>();
        msg.publish_time = r.get<std::uint64_t>();
        msg.data.assign(r.here(), r.here() + r.left());
        f.messages.push_back(std::move(msg));
        break;
      }
      case kChunk: {
        r.get<std::uint64_t>();  // message start time
        r.get<std::uint64_t>();  // message end time
        const auto size = r.get<std::uint64_t>();
        r.get<std::uint32_t>();  // crc
        const std::string compression = r.string();
        const auto n = r.get<std::uint64_t>();
        if (!compression.empty()) throw Error("compressed MCAP chunks (" + compression + ") are not supported");
        if (n != size || n > r.left()) throw Error("malformed MCAP chunk");
        Cursor inner(r.here(), static_cast<std::size_t>(n));
        bool unused = false;
        read_records(inner, f, unused);
        break;
      }
      case kFooter: footer_seen = true; break;
      default: break;  // Header, DataEnd, indexes, statistics, attachments, metadata
    }
  }
}

}  // namespace

Writer::Writer(const std::string& path, const std::string& profile, const std::string& library)
    : out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw Error("cannot write " + path);
  out_.write(kMagic, 8);
  std::string b;
  put_string(b, profile);
  put_string(b, library);
  record(kHeader, b);
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
  }
}

void Writer::record(std::uint8_t op, const std::string& body) {
  std::string h;
  put<std::uint8_t>(h, op);
  put<std::uint64_t>(h, body.size());
  out_.write(h.data(), static_cast<std::streamsize>(h.size()));
  out_.write(body.data(), static_cast<std::streamsize>(body.size()));
  if (!out_) throw Error("write failed");
}

void Writer::add_schema(const Schema& s) {
  std::string b;
  put<std::uint16_t>(b, s.id);
  put_string(b, s.name);
  put_string(b, s.encoding);
  put_string(b, s.data);
  record(kSchema, b);
}

void Writer::add_channel(const Channel& c) {
  std::string b, m;
  put<std::uint16_t>(b, c.id);
  put<std::uint16_t>(b, c.schema_id);
  put_string(b, c.topic);
  put_string(b, c.message_encoding);
  for (const auto& [k, v] : c.metadata) {
    put_string(m, k);
    put_string(m, v);
  }
  put_string(b, m);
  record(kChannel, b);
}

void Writer::add_message(const Message& msg) {
  std::string b;
  put<std::uint16_t>(b, msg.channel_id);
  put<std::uint32_t>(b, msg.sequence);
  put<std::uint64_t>(b, msg.log_time);
  put<std::uint64_t>(b, msg.publish_time);
  b.append(reinterpret_cast<const char*>(msg.data.data()), msg.data.size());
  record(kMessage, b);
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  std::string d;
  put<std::uint32_t>(d, 0);  // data section CRC not computed (0 = absent, per the spec)
  record(kDataEnd, d);
  std::string f;
  put<std::uint64_t>(f, 0);  // no summary section
  put<std::uint64_t>(f, 0);
  put<std::uint32_t>(f, 0);
  record(kFooter, f);
  out_.write(kMagic, 8);
  out_.close();
}

File read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open " + path);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0) throw Error(path + " is not an MCAP file (bad magic)");
  Cursor c(bytes.data() + 8, bytes.size() - 8);
  File f;
  bool footer = false;
  read_records(c, f, footer);
  if (!footer) throw Error(path + " has no footer: the recording was cut short");
  for (const auto& m : f.messages)
    if (!f.channels.count(m.channel_id)) throw Error("message on unknown channel " + std::to_string(m.channel_id));
  return f;
}

}  // namespace pivot::tap::mcap
