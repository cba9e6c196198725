#include "pivot/tap/value_text.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace pivot::tap {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ValueTextError((path.empty() ? std::string("sample") : path) + ": " + what);
}

std::string scalar(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected a single value");
  return n.Scalar();
}

std::int64_t to_int(const std::string& s, const std::string& path) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 0);
  if (s.empty() || *end || errno) fail(path, "'" + s + "' is not an integer");
  return v;
}

std::uint64_t to_uint(const std::string& s, const std::string& path) {
  if (!s.empty() && s[0] == '-') fail(path, "negative value for an unsigned member");
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 0);
  if (s.empty() || *end || errno) fail(path, "'" + s + "' is not an unsigned integer");
  return v;
}

double to_real(const std::string& s, const std::string& path) {
  if (s == "nan" || s == ".nan" || s == ".NaN") return std::nan("");
  if (s == "inf" || s == ".inf") return INFINITY;
  if (s == "-inf" || s == "-.inf") return -INFINITY;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end || errno == ERANGE) fail(path, "'" + s + "' is not a number");
  return v;
}

Value from_node(const YAML::Node& n, const Type& t, const std::string& path, int depth);

Value list_of(const YAML::Node& n, const Type& element, const std::string& path, int depth, std::size_t max, bool exact, const Type& array,
              std::size_t dim) {
  if (!n.IsSequence()) fail(path, "expected a list");
  if (n.size() > max || (exact && n.size() != max))
    fail(path, (exact ? "the array takes exactly " : "at most ") + std::to_string(max) + " elements, got " + std::to_string(n.size()));
  Value::List l;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    if (exact && dim + 1 < array.dims.size())
      l.items.push_back(list_of(n[i], element, p, depth + 1, array.dims[dim + 1], true, array, dim + 1));
    else
      l.items.push_back(from_node(n[i], element, p, depth + 1));
  }
  return {std::move(l)};
}

Value from_node(const YAML::Node& n, const Type& t, const std::string& path, int depth) {
  if (depth > kMaxValueTextDepth) fail(path, "nested deeper than " + std::to_string(kMaxValueTextDepth));
  switch (t.kind) {
    case Kind::Bool: {
      const std::string s = scalar(n, path);
      if (s == "true" || s == "True" || s == "1") return {true};
      if (s == "false" || s == "False" || s == "0") return {false};
      fail(path, "'" + s + "' is not true or false");
    }
    case Kind::Char: {
      const std::string s = scalar(n, path);
      if (s.size() != 1) fail(path, "expected one character");
      return {s};
    }
    case Kind::Octet:
    case Kind::UInt16:
    case Kind::UInt32:
    case Kind::UInt64: return {to_uint(scalar(n, path), path)};
    case Kind::Int16:
    case Kind::Int32:
    case Kind::Int64: return {to_int(scalar(n, path), path)};
    case Kind::Float32:
    case Kind::Float64: return {to_real(scalar(n, path), path)};
    case Kind::String: {
      const std::string s = scalar(n, path);
      if (t.bound && s.size() > t.bound) fail(path, "longer than the string's bound of " + std::to_string(t.bound));
      return {s};
    }
    case Kind::Enum: {
      const std::string s = scalar(n, path);
      for (const auto& e : t.enumerators)
        if (e.first == s) return {s};
      std::string names;
      for (const auto& e : t.enumerators) names += (names.empty() ? "" : ", ") + e.first;
      errno = 0;
      char* end = nullptr;
      const long long v = std::strtoll(s.c_str(), &end, 0);
      if (!s.empty() && !*end && !errno)
        for (const auto& e : t.enumerators)
          if (e.second == v) return {e.first};
      fail(path, "'" + s + "' is not an enumerator of " + t.name + " (" + names + ")");
    }
    case Kind::Struct: {
      if (!n.IsMap()) fail(path, "expected an object of " + t.name);
      for (const auto& kv : n) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
        bool known = false;
        for (const auto& m : t.members) known = known || m.name == key;
        if (!known) {
          std::string names;
          for (const auto& m : t.members) names += (names.empty() ? "" : ", ") + m.name;
          fail(path, t.name + " has no member '" + key + "' (members: " + names + ")");
        }
      }
      Value::Object o;
      const std::string prefix = path.empty() ? "" : path + ".";
      for (const auto& m : t.members) {
        const YAML::Node c = n[m.name];
        if (!c)
          o.fields.emplace_back(m.name, m.optional ? Value{} : zero_value(*m.type));
        else if (m.optional && c.IsNull())
          o.fields.emplace_back(m.name, Value{});
        else
          o.fields.emplace_back(m.name, from_node(c, *m.type, prefix + m.name, depth + 1));
      }
      return {std::move(o)};
    }
    case Kind::Sequence: return list_of(n, *t.element, path, depth, t.bound ? t.bound : std::size_t{1} << 20, false, t, 0);
    case Kind::Array: return list_of(n, *t.element, path, depth, t.dims[0], true, t, 0);
  }
  fail(path, "unknown type kind");
}

Value zero_of(const Type& t, int depth);

Value zero_array(const Type& t, std::size_t dim, int depth) {
  Value::List l;
  for (std::uint32_t i = 0; i < t.dims[dim]; ++i)
    l.items.push_back(dim + 1 < t.dims.size() ? zero_array(t, dim + 1, depth + 1) : zero_of(*t.element, depth + 1));
  return {std::move(l)};
}

Value zero_of(const Type& t, int depth) {
  if (depth > kMaxValueTextDepth) throw ValueTextError("type nested deeper than " + std::to_string(kMaxValueTextDepth));
  switch (t.kind) {
    case Kind::Bool: return {false};
    case Kind::Char: return {std::string(1, ' ')};
    case Kind::Octet:
    case Kind::UInt16:
    case Kind::UInt32:
    case Kind::UInt64: return {std::uint64_t{0}};
    case Kind::Int16:
    case Kind::Int32:
    case Kind::Int64: return {std::int64_t{0}};
    case Kind::Float32:
    case Kind::Float64: return {0.0};
    case Kind::String: return {std::string()};
    case Kind::Enum: return t.enumerators.empty() ? Value{std::int64_t{0}} : Value{t.enumerators.front().first};
    case Kind::Struct: {
      Value::Object o;
      for (const auto& m : t.members) o.fields.emplace_back(m.name, m.optional ? Value{} : zero_of(*m.type, depth + 1));
      return {std::move(o)};
    }
    case Kind::Sequence: return {Value::List{}};
    case Kind::Array: {
      std::uint64_t n = 1;
      for (auto d : t.dims) n *= d;
      if (n > (std::uint64_t{1} << 20)) throw ValueTextError("array of " + std::to_string(n) + " elements is too large to fill");
      return zero_array(t, 0, depth);
    }
  }
  throw ValueTextError("unknown type kind");
}

}  // namespace

Value zero_value(const Type& type) { return zero_of(type, 0); }

Value value_from_text(const std::string& text, const Type& type) {
  if (text.size() > kMaxValueTextBytes) throw ValueTextError("sample text longer than " + std::to_string(kMaxValueTextBytes) + " bytes");
  // yaml-cpp recurses per nesting level while parsing: refuse deep nesting before it does.
  int open = 0, deepest = 0;
  for (char c : text) {
    if (c == '{' || c == '[')
      deepest = std::max(deepest, ++open);
    else if ((c == '}' || c == ']') && open > 0)
      --open;
  }
  if (deepest > kMaxValueTextDepth) throw ValueTextError("sample text nested deeper than " + std::to_string(kMaxValueTextDepth));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ValueTextError(std::string("not JSON or YAML: ") + e.what());
  }
  if (!root || root.IsNull()) return zero_value(type);  // '' or '{}': every member zero
  return from_node(root, type, "", 0);
}

}  // namespace pivot::tap
