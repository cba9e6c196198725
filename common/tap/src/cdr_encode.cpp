#include "pivot/tap/cdr_encode.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "pivot/tap/cdr_decode.hpp"

namespace pivot::tap {
namespace {

class Writer {
 public:
  explicit Writer(int version) : version_(version) {}

  void align(std::size_t a) {
    a = std::min<std::size_t>(a, version_ == 2 ? 4 : 8);
    while (a > 1 && out_.size() % a) out_.push_back(0);
  }
  template <class T>
  void put(T v) {
    align(sizeof(T));
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // little endian hosts only (checked in encode_sample)
    out_.insert(out_.end(), b, b + sizeof(T));
  }
  // A DHEADER placeholder; returns where its size goes.
  std::size_t open_dheader() {
    put<std::uint32_t>(0);
    return out_.size();
  }
  void close_dheader(std::size_t after) {
    const auto n = static_cast<std::uint32_t>(out_.size() - after);
    std::memcpy(out_.data() + after - 4, &n, 4);
  }
  std::vector<std::uint8_t>& bytes() { return out_; }

  void value(const Value& v, const Type& t, const std::string& path) {
    if (++depth_ > kMaxCdrDepth) throw EncodeError("type nesting deeper than " + std::to_string(kMaxCdrDepth));
    struct Leave {
      int& d;
      ~Leave() { --d; }
    } leave{depth_};
    switch (t.kind) {
      case Kind::Bool: {
        const bool* b = std::get_if<bool>(&v.v);
        if (!b) fail(path, "expected true or false");
        put<std::uint8_t>(*b ? 1 : 0);
        return;
      }
      case Kind::Char: {
        const std::string* s = std::get_if<std::string>(&v.v);
        if (!s || s->size() != 1) fail(path, "expected a one-character string");
        put<std::uint8_t>(static_cast<std::uint8_t>((*s)[0]));
        return;
      }
      case Kind::Octet: put(integer<std::uint8_t>(v, path)); return;
      case Kind::Int16: put(integer<std::int16_t>(v, path)); return;
      case Kind::UInt16: put(integer<std::uint16_t>(v, path)); return;
      case Kind::Int32: put(integer<std::int32_t>(v, path)); return;
      case Kind::UInt32: put(integer<std::uint32_t>(v, path)); return;
      case Kind::Int64: put(integer<std::int64_t>(v, path)); return;
      case Kind::UInt64: put(integer<std::uint64_t>(v, path)); return;
      case Kind::Float32: put(static_cast<float>(real(v, path))); return;
      case Kind::Float64: put(real(v, path)); return;
      case Kind::String: {
        const std::string* s = std::get_if<std::string>(&v.v);
        if (!s) fail(path, "expected a string");
        if (t.bound && s->size() > t.bound) fail(path, "string longer than its bound " + std::to_string(t.bound));
        if (s->find('\0') != std::string::npos) fail(path, "string holds a NUL character");
        put<std::uint32_t>(static_cast<std::uint32_t>(s->size() + 1));
        out_.insert(out_.end(), s->begin(), s->end());
        out_.push_back(0);
        return;
      }
      case Kind::Enum: enumerator(v, t, path); return;
      case Kind::Struct: structure(v, t, path); return;
      case Kind::Sequence: {
        const auto* l = std::get_if<Value::List>(&v.v);
        if (!l) fail(path, "expected a list");
        if (t.bound && l->items.size() > t.bound) fail(path, "more than the sequence's bound of " + std::to_string(t.bound));
        const bool dh = version_ == 2 && !is_primitive(*t.element);
        const std::size_t h = dh ? open_dheader() : 0;
        put<std::uint32_t>(static_cast<std::uint32_t>(l->items.size()));
        for (std::size_t i = 0; i < l->items.size(); ++i) value(l->items[i], *t.element, path + "[" + std::to_string(i) + "]");
        if (dh) close_dheader(h);
        return;
      }
      case Kind::Array: {
        const bool dh = version_ == 2 && !is_primitive(*t.element);
        const std::size_t h = dh ? open_dheader() : 0;
        array(v, t, 0, path);
        if (dh) close_dheader(h);
        return;
      }
    }
    fail(path, "unknown type kind");
  }

 private:
  [[noreturn]] static void fail(const std::string& path, const std::string& what) {
    throw EncodeError((path.empty() ? std::string("sample") : path) + ": " + what);
  }

  template <class T>
  static T integer(const Value& v, const std::string& path) {
    if (const auto* i = std::get_if<std::int64_t>(&v.v)) {
      if (*i < 0 && !std::numeric_limits<T>::is_signed) fail(path, "negative value for an unsigned member");
      if (std::numeric_limits<T>::is_signed ? (*i < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
                                               *i > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
                                            : static_cast<std::uint64_t>(*i) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
        fail(path, std::to_string(*i) + " out of the member's range");
      return static_cast<T>(*i);
    }
    if (const auto* u = std::get_if<std::uint64_t>(&v.v)) {
      if (*u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) fail(path, std::to_string(*u) + " out of the member's range");
      return static_cast<T>(*u);
    }
    fail(path, "expected an integer");
  }
  static double real(const Value& v, const std::string& path) {
    if (const auto* d = std::get_if<double>(&v.v)) return *d;
    if (const auto* i = std::get_if<std::int64_t>(&v.v)) return static_cast<double>(*i);
    if (const auto* u = std::get_if<std::uint64_t>(&v.v)) return static_cast<double>(*u);
    fail(path, "expected a number");
  }

  void enumerator(const Value& v, const Type& t, const std::string& path) {
    std::int64_t value = 0;
    bool found = false;
    if (const auto* s = std::get_if<std::string>(&v.v)) {
      for (const auto& [name, val] : t.enumerators)
        if (name == *s) {
          value = val;
          found = true;
        }
      if (!found) fail(path, "'" + *s + "' is not an enumerator of " + t.name);
    } else {
      value = integer<std::int32_t>(v, path);
      for (const auto& e : t.enumerators) found = found || e.second == value;
      if (!found) fail(path, std::to_string(value) + " is not a value of " + t.name);
    }
    switch (primitive_size(t, version_)) {
      case 1: put(static_cast<std::int8_t>(value)); break;
      case 2: put(static_cast<std::int16_t>(value)); break;
      default: put(static_cast<std::int32_t>(value)); break;
    }
  }

  void array(const Value& v, const Type& t, std::size_t dim, const std::string& path) {
    const auto* l = std::get_if<Value::List>(&v.v);
    if (!l) fail(path, "expected a list");
    if (l->items.size() != t.dims[dim])
      fail(path, "the array takes exactly " + std::to_string(t.dims[dim]) + " elements, got " + std::to_string(l->items.size()));
    for (std::size_t i = 0; i < l->items.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (dim + 1 < t.dims.size())
        array(l->items[i], t, dim + 1, p);
      else
        value(l->items[i], *t.element, p);
    }
  }

  void structure(const Value& v, const Type& t, const std::string& path) {
    const auto* o = std::get_if<Value::Object>(&v.v);
    if (!o) fail(path, "expected an object of " + t.name);
    for (const auto& f : o->fields) {
      bool known = false;
      for (const auto& m : t.members) known = known || m.name == f.first;
      if (!known) fail(path, t.name + " has no member '" + f.first + "'");
    }
    auto field = [&](const Member& m) -> const Value* {
      for (const auto& f : o->fields)
        if (f.first == m.name) return &f.second;
      return nullptr;
    };
    const std::string prefix = path.empty() ? "" : path + ".";
    if (t.extensibility == Extensibility::Mutable) {
      if (version_ != 2) fail(path, "mutable type " + t.name + " cannot be written as XCDR1 (parameter list)");
      const std::size_t h = open_dheader();
      for (const auto& m : t.members) {
        const Value* f = field(m);
        if (!f) fail(prefix + m.name, "missing");
        if (m.optional && std::holds_alternative<std::monostate>(f->v)) continue;
        // EMHEADER with LC 4: the member's length follows as NEXTINT.
        put<std::uint32_t>((m.key ? 0x80000000u : 0u) | (4u << 28) | (m.id & 0x0fffffffu));
        const std::size_t len = open_dheader();
        value(*f, *m.type, prefix + m.name);
        close_dheader(len);
      }
      close_dheader(h);
      return;
    }
    const bool dh = version_ == 2 && t.extensibility == Extensibility::Appendable;
    const std::size_t h = dh ? open_dheader() : 0;
    for (const auto& m : t.members) {
      const Value* f = field(m);
      if (!f) fail(prefix + m.name, "missing");
      if (m.optional) {
        if (version_ != 2) fail(prefix + m.name, "optional members cannot be written as XCDR1");
        const bool present = !std::holds_alternative<std::monostate>(f->v);
        put<std::uint8_t>(present ? 1 : 0);
        if (!present) continue;
      }
      value(*f, *m.type, prefix + m.name);
    }
    if (dh) close_dheader(h);
  }

  std::vector<std::uint8_t> out_;
  int version_;
  int depth_ = 0;
};

}  // namespace

std::vector<std::uint8_t> encode_sample(const Value& v, const Type& type, int xcdr_version) {
  static_assert(std::endian::native == std::endian::little, "the encoder writes the host's byte order as little endian");
  if (xcdr_version != 1 && xcdr_version != 2) throw EncodeError("XCDR version must be 1 or 2");
  Writer w(xcdr_version);
  w.value(v, type, "");
  std::vector<std::uint8_t> body = std::move(w.bytes());
  // Encapsulation (little endian): CDR_LE; XCDR2: CDR2_LE (final), D_CDR2_LE (appendable),
  // PL_CDR2_LE (mutable). The options' low bits count the padding that rounds the body to 4.
  std::uint8_t id = 0x01;
  if (xcdr_version == 2)
    id = type.kind == Kind::Struct && type.extensibility == Extensibility::Mutable      ? 0x0b
         : type.kind == Kind::Struct && type.extensibility == Extensibility::Appendable ? 0x09
                                                                                        : 0x07;
  const std::uint8_t pad = static_cast<std::uint8_t>((4 - body.size() % 4) % 4);
  body.resize(body.size() + pad, 0);
  const std::uint8_t header[4] = {0x00, id, 0x00, pad};
  body.insert(body.begin(), header, header + 4);
  return body;
}

}  // namespace pivot::tap
