#include "pivot/tap/value.hpp"

#include <cmath>
#include <cstdio>

namespace pivot::tap {
namespace {

std::string number(double d) {
  if (std::isnan(d)) return "\"nan\"";
  if (std::isinf(d)) return d > 0 ? "\"inf\"" : "\"-inf\"";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}

void quote(const std::string& s, std::string& out) {
  out += '"';
  for (const unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}

void json(const Value& v, std::string& out) {
  std::visit(
      [&](const auto& x) -> void {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, std::monostate>)
          out += "null";
        else if constexpr (std::is_same_v<X, bool>)
          out += x ? "true" : "false";
        else if constexpr (std::is_same_v<X, std::int64_t> || std::is_same_v<X, std::uint64_t>)
          out += std::to_string(x);
        else if constexpr (std::is_same_v<X, double>)
          out += number(x);
        else if constexpr (std::is_same_v<X, std::string>)
          quote(x, out);
        else if constexpr (std::is_same_v<X, Value::List>) {
          out += '[';
          for (std::size_t i = 0; i < x.items.size(); ++i) {
            if (i) out += ',';
            json(x.items[i], out);
          }
          out += ']';
        } else {
          out += '{';
          for (std::size_t i = 0; i < x.fields.size(); ++i) {
            if (i) out += ',';
            quote(x.fields[i].first, out);
            out += ':';
            json(x.fields[i].second, out);
          }
          out += '}';
        }
      },
      v.v);
}

}  // namespace

std::string to_json(const Value& v) {
  std::string out;
  json(v, out);
  return out;
}

void flatten(const Value& v, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  if (const auto* l = std::get_if<Value::List>(&v.v)) {
    for (std::size_t i = 0; i < l->items.size(); ++i) flatten(l->items[i], prefix + "[" + std::to_string(i) + "]", out);
  } else if (const auto* o = std::get_if<Value::Object>(&v.v)) {
    for (const auto& [name, field] : o->fields) flatten(field, prefix.empty() ? name : prefix + "." + name, out);
  } else if (const auto* s = std::get_if<std::string>(&v.v)) {
    out.emplace_back(prefix, *s);
  } else if (const auto* d = std::get_if<double>(&v.v)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", *d);
    out.emplace_back(prefix, buf);
  } else {
    out.emplace_back(prefix, to_json(v));
  }
}

}  // namespace pivot::tap
