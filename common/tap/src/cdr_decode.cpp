#include "pivot/tap/cdr_decode.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

namespace pivot::tap {
namespace {

constexpr std::uint64_t kSaturated = std::numeric_limits<std::uint64_t>::max();

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) { return a && b > kSaturated / a ? kSaturated : a * b; }
std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) { return b > kSaturated - a ? kSaturated : a + b; }

class Reader {
 public:
  Reader(std::span<const std::uint8_t> body, const Encapsulation& e) : d_(body), e_(e) {}

  void align(std::size_t a) {
    a = std::min<std::size_t>(a, e_.xcdr_version == 2 ? 4 : 8);
    if (a > 1) pos_ = (pos_ + a - 1) / a * a;
  }
  template <class T>
  T read() {
    align(sizeof(T));
    need(sizeof(T));
    T v;
    std::memcpy(&v, d_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (e_.little_endian != (std::endian::native == std::endian::little)) v = swap(v);
    return v;
  }
  std::string read_string(std::uint32_t bound) {
    const auto n = read<std::uint32_t>();
    if (n == 0) throw CdrError("string without terminating NUL at offset " + std::to_string(pos_));
    if (bound && n - 1 > bound) throw CdrError("string longer than its bound " + std::to_string(bound));
    need(n);
    std::string s(reinterpret_cast<const char*>(d_.data() + pos_), n - 1);
    pos_ += n;
    return s;
  }
  void need(std::size_t n) const {
    if (pos_ + n > d_.size())
      throw CdrError("sample truncated: need " + std::to_string(n) + " bytes at offset " + std::to_string(pos_) + " of " +
                     std::to_string(d_.size()));
  }
  std::size_t pos() const { return pos_; }
  void seek(std::size_t p) {
    if (p > d_.size()) throw CdrError("member length runs past the end of the sample");
    pos_ = p;
  }
  int version() const { return e_.xcdr_version; }

  Value value(const Type& t) {
    // Types come from outside (discovery, a recording's schema): bounded nesting, and no
    // collection may claim more elements than the bytes left could hold.
    if (++depth_ > kMaxCdrDepth) throw CdrError("type nesting deeper than " + std::to_string(kMaxCdrDepth));
    struct Leave {
      int& d;
      ~Leave() { --d; }
    } leave{depth_};
    switch (t.kind) {
      case Kind::Bool: return {read<std::uint8_t>() != 0};
      case Kind::Char: return {std::string(1, static_cast<char>(read<std::uint8_t>()))};
      case Kind::Octet: return {std::uint64_t{read<std::uint8_t>()}};
      case Kind::Int16: return {std::int64_t{read<std::int16_t>()}};
      case Kind::UInt16: return {std::uint64_t{read<std::uint16_t>()}};
      case Kind::Int32: return {std::int64_t{read<std::int32_t>()}};
      case Kind::UInt32: return {std::uint64_t{read<std::uint32_t>()}};
      case Kind::Int64: return {read<std::int64_t>()};
      case Kind::UInt64: return {read<std::uint64_t>()};
      case Kind::Float32: return {double{read<float>()}};
      case Kind::Float64: return {read<double>()};
      case Kind::String: return {read_string(t.bound)};
      case Kind::Enum: return enumerator(t);
      case Kind::Struct: return structure(t);
      case Kind::Sequence: {
        const bool dh = version() == 2 && !is_primitive(*t.element);
        if (dh) read<std::uint32_t>();
        const auto n = read<std::uint32_t>();
        if (t.bound && n > t.bound) throw CdrError("sequence longer than its bound " + std::to_string(t.bound));
        check_count(n, *t.element, "sequence");
        Value::List l;
        l.items.reserve(n);
        for (std::uint32_t i = 0; i < n; ++i) l.items.push_back(value(*t.element));
        return {std::move(l)};
      }
      case Kind::Array: {
        if (version() == 2 && !is_primitive(*t.element)) read<std::uint32_t>();
        std::uint64_t n = 1;
        for (const auto d : t.dims) n = saturating_mul(n, d);
        check_count(n, *t.element, "array");
        return array(t, 0);
      }
    }
    throw CdrError("unknown type kind");
  }

 private:
  template <class T>
  static T swap(T v) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

  // The fewest bytes a value of `t` takes (alignment left out: a lower bound).
  std::uint64_t min_size(const Type& t, int depth = 0) const {
    if (depth > kMaxCdrDepth) throw CdrError("type nesting deeper than " + std::to_string(kMaxCdrDepth));
    const bool dheader = version() == 2 && (t.kind == Kind::Sequence || t.kind == Kind::Array) && !is_primitive(*t.element);
    switch (t.kind) {
      case Kind::String: return 5;  // length + NUL
      case Kind::Sequence: return dheader ? 8 : 4;
      case Kind::Array: {
        std::uint64_t n = 1;
        for (const auto d : t.dims) n = saturating_mul(n, d);
        return saturating_add(dheader ? 4 : 0, saturating_mul(n, min_size(*t.element, depth + 1)));
      }
      case Kind::Struct: {
        if (t.extensibility == Extensibility::Mutable || (version() == 2 && t.extensibility == Extensibility::Appendable)) return 4;
        std::uint64_t sum = 0;
        for (const auto& m : t.members) sum = saturating_add(sum, m.optional ? 1 : min_size(*m.type, depth + 1));
        return sum;
      }
      default: return primitive_size(t, version());
    }
  }

  void check_count(std::uint64_t n, const Type& element, const char* what) const {
    const std::uint64_t left = d_.size() - std::min(pos_, d_.size());
    const std::uint64_t each = min_size(element);
    if ((each > 0 && saturating_mul(n, each) > left) || (each == 0 && n > kMaxEmptyElements))
      throw CdrError(std::string(what) + " of " + std::to_string(n) + " elements needs more than the " + std::to_string(left) +
                     " bytes left in the sample");
  }

  Value enumerator(const Type& t) {
    std::int64_t v = 0;
    switch (primitive_size(t, version())) {
      case 1: v = read<std::int8_t>(); break;
      case 2: v = read<std::int16_t>(); break;
      default: v = read<std::int32_t>(); break;
    }
    for (const auto& [name, value] : t.enumerators)
      if (value == v) return {name};
    return {v};  // an unknown enumerator is shown as its number
  }

  Value array(const Type& t, std::size_t dim) {
    Value::List l;
    l.items.reserve(t.dims[dim]);
    for (std::uint32_t i = 0; i < t.dims[dim]; ++i) l.items.push_back(dim + 1 < t.dims.size() ? array(t, dim + 1) : value(*t.element));
    return {std::move(l)};
  }

  Value structure(const Type& t) {
    Value::Object o;
    if (t.extensibility == Extensibility::Mutable) {
      if (version() != 2) throw CdrError("mutable type " + t.name + " in XCDR1 (parameter list) is not supported");
      const auto size = read<std::uint32_t>();
      const std::size_t end = pos_ + size;
      need(size);
      // Members come in any order on the wire; they are given in the type's order, an absent
      // optional member as null (as for final and appendable types).
      std::vector<std::optional<Value>> slot(t.members.size());
      while (pos_ < end) {
        const auto em = read<std::uint32_t>();
        const std::uint32_t id = em & 0x0fffffffu, lc = (em >> 28) & 7u;
        std::size_t len = 0;
        const std::size_t start_after_header = pos_;
        std::size_t member_start = pos_;
        if (lc < 4) {
          len = std::size_t{1} << lc;
        } else {
          const auto next = read<std::uint32_t>();
          if (lc == 4) {
            len = next;
            member_start = pos_;
          } else {
            len = 4 + std::size_t{next} * (lc == 5 ? 1 : lc == 6 ? 4 : 8);
            member_start = start_after_header;
            pos_ = start_after_header;
          }
        }
        std::size_t k = t.members.size();
        for (std::size_t c = 0; c < t.members.size(); ++c)
          if (t.members[c].id == id) k = c;
        if (k < t.members.size()) {
          pos_ = member_start;
          slot[k] = value(*t.members[k].type);
        }
        seek(member_start + len);
      }
      seek(end);
      for (std::size_t k = 0; k < t.members.size(); ++k)
        if (slot[k])
          o.fields.emplace_back(t.members[k].name, std::move(*slot[k]));
        else if (t.members[k].optional)
          o.fields.emplace_back(t.members[k].name, Value{});
      return {std::move(o)};
    }
    std::size_t end = 0;
    if (version() == 2 && t.extensibility == Extensibility::Appendable) {
      const auto size = read<std::uint32_t>();
      end = pos_ + size;
      need(size);
    }
    for (const auto& m : t.members) {
      if (end && pos_ >= end) break;  // a shorter (older) appendable type: remaining members absent
      if (m.optional) {
        if (version() != 2) throw CdrError("optional member " + m.name + " in XCDR1 is not supported");
        if (read<std::uint8_t>() == 0) {
          o.fields.emplace_back(m.name, Value{});
          continue;
        }
      }
      o.fields.emplace_back(m.name, value(*m.type));
    }
    if (end) seek(end);  // skip members of a newer (longer) appendable type
    return {std::move(o)};
  }

  std::span<const std::uint8_t> d_;
  Encapsulation e_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

Encapsulation encapsulation_of(std::span<const std::uint8_t> sample) {
  if (sample.size() < 4) throw CdrError("sample shorter than its 4-byte encapsulation header");
  Encapsulation e;
  e.id = static_cast<std::uint16_t>(sample[0] << 8 | sample[1]);
  if (e.id > 0x000b || e.id == 0x0004 || e.id == 0x0005) throw CdrError("unknown encapsulation 0x" + std::to_string(e.id));
  e.little_endian = (e.id & 1) != 0;
  e.xcdr_version = e.id >= 0x0006 ? 2 : 1;
  e.parameter_list = e.id == 0x0002 || e.id == 0x0003;
  return e;
}

Value decode_sample(std::span<const std::uint8_t> sample, const Type& type) {
  const Encapsulation e = encapsulation_of(sample);
  if (e.parameter_list) throw CdrError("PL_CDR (XCDR1 mutable) samples are not supported");
  Reader r(sample.subspan(4), e);
  return r.value(type);
}

}  // namespace pivot::tap
