#include "pivot/tap/mcap.hpp"

#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <memory>

namespace pivot::tap::mcap {
namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0b,
  kSummaryOffset = 0x0e,
  kDataEnd = 0x0f
};
constexpr std::uint64_t kMaxRecordBytes = kMaxChunkBytes;  // any record, chunks included

// All MCAP integers are little-endian.
template <class T>
void put(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff);
}
void put_string(std::string& b, const std::string& s) {
  put<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}

std::string record_bytes(std::uint8_t op, const std::string& body) {
  std::string r;
  r.reserve(9 + body.size());
  put<std::uint8_t>(r, op);
  put<std::uint64_t>(r, body.size());
  r += body;
  return r;
}

class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  template <class T>
  T get() {
    need(sizeof(T));
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= std::uint64_t{p_[pos_ + i]} << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string bytes(std::uint64_t n) {
    need(n);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::string string() { return bytes(get<std::uint32_t>()); }
  std::size_t left() const { return n_ - pos_; }
  const std::uint8_t* here() const { return p_ + pos_; }
  void skip(std::uint64_t n) {
    need(n);
    pos_ += static_cast<std::size_t>(n);
  }

 private:
  void need(std::uint64_t n) const {
    if (n > n_ - pos_) throw Error("malformed MCAP record: a field runs past the end of its record");
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

// Bytes of the file or of a buffer, read in order.
class Source {
 public:
  virtual ~Source() = default;
  virtual std::uint64_t left() const = 0;
  // Reads exactly n bytes (n <= left()).
  virtual void read(std::uint8_t* dst, std::size_t n) = 0;
  virtual void skip(std::uint64_t n) = 0;
};

class FileSource : public Source {
 public:
  explicit FileSource(const std::string& path) : in_(path, std::ios::binary) {
    if (!in_) throw Error("cannot open " + path);
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
  }
  std::uint64_t left() const override { return size_ - pos_; }
  void read(std::uint8_t* dst, std::size_t n) override {
    if (n == 0) return;
    in_.read(reinterpret_cast<char*>(dst), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) throw Error("read error");
    pos_ += n;
  }
  void skip(std::uint64_t n) override {
    pos_ += n;
    in_.seekg(static_cast<std::streamoff>(pos_));
  }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0, pos_ = 0;
};

class BufferSource : public Source {
 public:
  explicit BufferSource(std::span<const std::uint8_t> b) : b_(b) {}
  std::uint64_t left() const override { return b_.size() - pos_; }
  void read(std::uint8_t* dst, std::size_t n) override {
    if (n == 0) return;  // dst may be null (an empty record body): memcpy must not see it
    std::memcpy(dst, b_.data() + pos_, n);
    pos_ += n;
  }
  void skip(std::uint64_t n) override { pos_ += static_cast<std::size_t>(n); }

 private:
  std::span<const std::uint8_t> b_;
  std::size_t pos_ = 0;
};

class RecordParser {
 public:
  RecordParser(const Handlers& h, ReadReport& r) : h_(h), report_(r) {}

  // One record's body; `in_chunk`: records inside a chunk (no chunk may nest).
  void parse(std::uint8_t op, Cursor r, bool in_chunk) {
    switch (op) {
      case kSchema: {
        Schema s;
        s.id = r.get<std::uint16_t>();
        s.name = r.string();
        s.encoding = r.string();
        s.data = r.bytes(r.get<std::uint32_t>());
        if (h_.schema) h_.schema(s);
        break;
      }
      case kChannel: {
        Channel ch;
        ch.id = r.get<std::uint16_t>();
        ch.schema_id = r.get<std::uint16_t>();
        ch.topic = r.string();
        ch.message_encoding = r.string();
        const auto map_len = r.get<std::uint32_t>();
        if (map_len > r.left()) throw Error("malformed MCAP channel: metadata runs past its record");
        Cursor m(r.here(), map_len);
        while (m.left() > 0) {
          std::string k = m.string();
          ch.metadata[k] = m.string();
        }
        if (h_.channel) h_.channel(ch);
        break;
      }
      case kMessage: {
        Message msg;
        msg.channel_id = r.get<std::uint16_t>();
        msg.sequence = r.get<std::uint32_t>();
        msg.log_time = r.get<std::uint64_t>();
        msg.publish_time = r.get<std::uint64_t>();
        msg.data.assign(r.here(), r.here() + r.left());
        ++report_.messages;
        if (h_.message) h_.message(msg);
        break;
      }
      case kChunk: {
        if (in_chunk) throw Error("malformed MCAP file: a chunk inside a chunk");
        r.get<std::uint64_t>();  // message start time
        r.get<std::uint64_t>();  // message end time
        const auto size = r.get<std::uint64_t>();
        r.get<std::uint32_t>();  // crc (not checked)
        const std::string compression = r.string();
        const auto n = r.get<std::uint64_t>();
        if (n > r.left()) throw Error("malformed MCAP chunk: its records run past the chunk");
        if (size > kMaxChunkBytes)
          throw Error("MCAP chunk of " + std::to_string(size) + " bytes exceeds the limit of " + std::to_string(kMaxChunkBytes));
        std::vector<std::uint8_t> plain;
        const std::uint8_t* records = r.here();
        if (compression == "zstd") {
          plain.resize(static_cast<std::size_t>(size));
          const std::size_t got = ZSTD_decompress(plain.data(), plain.size(), r.here(), static_cast<std::size_t>(n));
          if (ZSTD_isError(got)) throw Error(std::string("MCAP chunk: zstd: ") + ZSTD_getErrorName(got));
          if (got != size) throw Error("MCAP chunk: decompressed size differs from the chunk's uncompressed_size");
          records = plain.data();
        } else if (!compression.empty()) {
          throw Error("MCAP chunks compressed with '" + compression + "' are not supported (zstd or none)");
        } else if (n != size) {
          throw Error("malformed MCAP chunk: uncompressed_size differs from its records' size");
        }
        Cursor inner(records, static_cast<std::size_t>(size));
        while (inner.left() > 0) {
          const auto iop = inner.get<std::uint8_t>();
          const auto len = inner.get<std::uint64_t>();
          if (len > inner.left()) throw Error("malformed MCAP chunk: a record runs past the chunk");
          Cursor body(inner.here(), static_cast<std::size_t>(len));
          inner.skip(len);
          parse(iop, body, true);
        }
        ++report_.chunks;
        break;
      }
      case kFooter: report_.footer = true; break;
      default: break;  // Header, DataEnd, indexes, statistics, attachments, metadata
    }
  }

 private:
  const Handlers& h_;
  ReadReport& report_;
};

ReadReport read_source(Source& src, const std::string& what, const Handlers& handlers) {
  std::uint8_t magic[8];
  if (src.left() < 8) throw Error(what + " is not an MCAP file (too short)");
  src.read(magic, 8);
  if (std::memcmp(magic, kMagic, 8) != 0) throw Error(what + " is not an MCAP file (bad magic)");
  ReadReport report;
  report.valid_bytes = 8;
  RecordParser parser(handlers, report);
  std::vector<std::uint8_t> body;
  bool data_end = false;
  while (src.left() > 0 && !report.footer) {
    if (src.left() < 9) {
      report.truncated = true;
      break;
    }
    std::uint8_t head[9];
    src.read(head, 9);
    Cursor h(head, 9);
    const auto op = h.get<std::uint8_t>();
    const auto len = h.get<std::uint64_t>();
    if (len > kMaxRecordBytes)
      throw Error(what + ": MCAP record of " + std::to_string(len) + " bytes exceeds the limit of " + std::to_string(kMaxRecordBytes));
    if (len > src.left()) {
      report.truncated = true;
      break;
    }                                     // cut off while this record was written
    if (op == kDataEnd) data_end = true;  // the summary repeats schemas and channels: not handed out twice
    if (op == kFooter || (!data_end && (op == kMessage || op == kChunk || op == kSchema || op == kChannel))) {
      body.resize(static_cast<std::size_t>(len));
      src.read(body.data(), body.size());
      try {
        parser.parse(op, Cursor(body.data(), body.size()), false);
      } catch (const Error& e) {
        throw Error(what + " at byte " + std::to_string(report.valid_bytes) + ": " + e.what());
      }
    } else {
      src.skip(len);  // indexes, statistics, attachments: not needed to stream the data
    }
    report.valid_bytes += 9 + len;
  }
  return report;
}

}  // namespace

Writer::Writer(const std::string& path, const WriterOptions& options, const std::string& profile, const std::string& library)
    : out_(path, std::ios::binary | std::ios::trunc), options_(options) {
  if (!out_) throw Error("cannot write " + path);
  out_.write(kMagic, 8);
  offset_ = 8;
  std::string b;
  put_string(b, profile);
  put_string(b, library);
  record(kHeader, b);
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {}
}

void Writer::record(std::uint8_t op, const std::string& body) {
  const std::string r = record_bytes(op, body);
  out_.write(r.data(), static_cast<std::streamsize>(r.size()));
  if (!out_) throw Error("write failed");
  offset_ += r.size();
}

namespace {
std::string schema_body(const Schema& s) {
  std::string b;
  put<std::uint16_t>(b, s.id);
  put_string(b, s.name);
  put_string(b, s.encoding);
  put_string(b, s.data);
  return b;
}
std::string channel_body(const Channel& c) {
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
  return b;
}
}  // namespace

void Writer::add_schema(const Schema& s) {
  record(kSchema, schema_body(s));
  schemas_.push_back(s);
}

void Writer::add_channel(const Channel& c) {
  record(kChannel, channel_body(c));
  channels_.push_back(c);
  channel_counts_.emplace(c.id, 0);
}

void Writer::add_message(const Message& msg) {
  std::string b;
  put<std::uint16_t>(b, msg.channel_id);
  put<std::uint32_t>(b, msg.sequence);
  put<std::uint64_t>(b, msg.log_time);
  put<std::uint64_t>(b, msg.publish_time);
  b.append(reinterpret_cast<const char*>(msg.data.data()), msg.data.size());
  if (chunk_.empty()) chunk_start_ = chunk_end_ = msg.log_time;
  chunk_start_ = std::min(chunk_start_, msg.log_time);
  chunk_end_ = std::max(chunk_end_, msg.log_time);
  chunk_messages_[msg.channel_id].emplace_back(msg.log_time, chunk_.size());
  chunk_ += record_bytes(kMessage, b);
  ++message_count_;
  ++channel_counts_[msg.channel_id];
  first_time_ = std::min(first_time_, msg.log_time);
  last_time_ = std::max(last_time_, msg.log_time);
  if (chunk_.size() >= options_.chunk_size) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_.empty()) return;
  std::string data;
  std::string compression;
  if (options_.compression == Compression::Zstd) {
    data.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(data.data(), data.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(n)) throw Error(std::string("zstd: ") + ZSTD_getErrorName(n));
    data.resize(n);
    compression = "zstd";
  } else {
    data = chunk_;
  }
  std::string b;
  put<std::uint64_t>(b, chunk_start_);
  put<std::uint64_t>(b, chunk_end_);
  put<std::uint64_t>(b, chunk_.size());
  put<std::uint32_t>(b, 0);  // uncompressed CRC not computed (0 = absent, per the spec)
  put_string(b, compression);
  put<std::uint64_t>(b, data.size());
  b += data;
  const std::uint64_t start = offset_;
  record(kChunk, b);
  ChunkIndex entry{chunk_start_, chunk_end_, start, offset_ - start, data.size(), chunk_.size(), {}, 0};
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_messages_) {
    std::string m, list;
    put<std::uint16_t>(m, channel);
    for (const auto& [time, at] : entries) {
      put<std::uint64_t>(list, time);
      put<std::uint64_t>(list, at);
    }
    put<std::uint32_t>(m, static_cast<std::uint32_t>(list.size()));
    m += list;
    entry.message_index_offsets[channel] = offset_;
    record(kMessageIndex, m);
  }
  entry.message_index_length = offset_ - indexes_start;
  index_.push_back(std::move(entry));
  chunk_.clear();
  chunk_messages_.clear();
}

void Writer::flush() {
  close_chunk();
  out_.flush();
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  close_chunk();
  std::string d;
  put<std::uint32_t>(d, 0);  // data section CRC not computed
  record(kDataEnd, d);
  // Summary section: one group per record kind, each located by a SummaryOffset record.
  const std::uint64_t summary_start = offset_;
  std::vector<std::pair<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>>> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::string>& bodies) {
    if (bodies.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& body : bodies) record(op, body);
    groups.push_back({op, {start, offset_ - start}});
  };
  std::vector<std::string> bodies;
  for (const auto& s : schemas_) bodies.push_back(schema_body(s));
  group(kSchema, bodies);
  bodies.clear();
  for (const auto& c : channels_) bodies.push_back(channel_body(c));
  group(kChannel, bodies);
  std::string st, counts;
  put<std::uint64_t>(st, message_count_);
  put<std::uint16_t>(st, static_cast<std::uint16_t>(schemas_.size()));
  put<std::uint32_t>(st, static_cast<std::uint32_t>(channels_.size()));
  put<std::uint32_t>(st, 0);  // attachments
  put<std::uint32_t>(st, 0);  // metadata
  put<std::uint32_t>(st, static_cast<std::uint32_t>(index_.size()));
  put<std::uint64_t>(st, message_count_ ? first_time_ : 0);
  put<std::uint64_t>(st, last_time_);
  for (const auto& [id, n] : channel_counts_) {
    put<std::uint16_t>(counts, id);
    put<std::uint64_t>(counts, n);
  }
  put<std::uint32_t>(st, static_cast<std::uint32_t>(counts.size()));
  st += counts;
  group(kStatistics, {st});
  bodies.clear();
  for (const auto& c : index_) {
    std::string b;
    put<std::uint64_t>(b, c.start_time);
    put<std::uint64_t>(b, c.end_time);
    put<std::uint64_t>(b, c.offset);
    put<std::uint64_t>(b, c.length);
    std::string offsets;
    for (const auto& [channel, at] : c.message_index_offsets) {
      put<std::uint16_t>(offsets, channel);
      put<std::uint64_t>(offsets, at);
    }
    put<std::uint32_t>(b, static_cast<std::uint32_t>(offsets.size()));
    b += offsets;
    put<std::uint64_t>(b, c.message_index_length);
    put_string(b, options_.compression == Compression::Zstd ? "zstd" : "");
    put<std::uint64_t>(b, c.compressed_size);
    put<std::uint64_t>(b, c.uncompressed_size);
    bodies.push_back(b);
  }
  group(kChunkIndex, bodies);
  const std::uint64_t offsets_start = offset_;
  for (const auto& [op, where] : groups) {
    std::string b;
    put<std::uint8_t>(b, op);
    put<std::uint64_t>(b, where.first);
    put<std::uint64_t>(b, where.second);
    record(kSummaryOffset, b);
  }
  std::string f;
  put<std::uint64_t>(f, summary_start);
  put<std::uint64_t>(f, offsets_start);
  put<std::uint32_t>(f, 0);  // summary CRC not computed
  record(kFooter, f);
  out_.write(kMagic, 8);
  out_.close();
}

ReadReport read_stream(const std::string& path, const Handlers& handlers) {
  FileSource src(path);
  return read_source(src, path, handlers);
}

ReadReport read_bytes(std::span<const std::uint8_t> bytes, const Handlers& handlers) {
  BufferSource src(bytes);
  return read_source(src, "MCAP data", handlers);
}

File read_file(const std::string& path) {
  File f;
  Handlers h;
  h.schema = [&](const Schema& s) { f.schemas[s.id] = s; };
  h.channel = [&](const Channel& c) { f.channels[c.id] = c; };
  h.message = [&](const Message& m) { f.messages.push_back(m); };
  f.report = read_stream(path, h);
  for (const auto& [id, c] : f.channels)
    if (!f.schemas.count(c.schema_id)) throw Error("channel " + c.topic + " refers to unknown schema " + std::to_string(c.schema_id));
  for (const auto& m : f.messages)
    if (!f.channels.count(m.channel_id)) throw Error("message on unknown channel " + std::to_string(m.channel_id));
  return f;
}

}  // namespace pivot::tap::mcap
