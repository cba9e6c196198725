#include "pivot/tap/idl_text.hpp"

#include <cctype>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace pivot::tap {
namespace {

std::vector<std::string> split_scope(const std::string& scoped) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto p = scoped.find("::", start);
    parts.push_back(scoped.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos) break;
    start = p + 2;
  }
  return parts;
}

// ---- emission ----

struct Emitter {
  std::ostringstream out;
  std::set<const Type*> done;

  std::string spell(const Type& t) {
    switch (t.kind) {
      case Kind::String: return t.bound ? "string<" + std::to_string(t.bound) + ">" : "string";
      case Kind::Enum:
      case Kind::Struct: return t.name;  // scoped, resolved outward from the use
      case Kind::Sequence: return "sequence<" + spell(*t.element) + (t.bound ? ", " + std::to_string(t.bound) : "") + ">";
      case Kind::Array: return spell(*t.element);  // dimensions follow the member name
      default: return idl_name(t.kind);
    }
  }

  void deps(const Type& t) {
    if (t.element) deps(*t.element);
    if (t.kind == Kind::Struct || t.kind == Kind::Enum) define(t);
  }

  void define(const Type& t) {
    if (!done.insert(&t).second) return;
    for (const auto& m : t.members) deps(*m.type);
    auto scope = split_scope(t.name);
    const std::string local = scope.back();
    scope.pop_back();
    for (const auto& s : scope) out << "module " << s << " { ";
    if (!scope.empty()) out << "\n";
    if (t.kind == Kind::Enum) {
      if (t.bit_bound != 32) out << "  @bit_bound(" << t.bit_bound << ")\n";
      out << "  enum " << local << " {";
      std::int32_t next = 0;
      for (std::size_t i = 0; i < t.enumerators.size(); ++i) {
        const auto& [name, value] = t.enumerators[i];
        out << (i ? ", " : " ");
        if (value != next) out << "@value(" << value << ") ";
        out << name;
        next = value + 1;
      }
      out << " };\n";
    } else {
      const char* ext = t.extensibility == Extensibility::Final        ? "@final"
                        : t.extensibility == Extensibility::Appendable ? "@appendable"
                                                                       : "@mutable";
      out << "  " << ext << " struct " << local << " {\n";
      for (const auto& m : t.members) {
        out << "    ";
        if (m.key) out << "@key ";
        if (m.optional) out << "@optional ";
        if (t.extensibility == Extensibility::Mutable) out << "@id(" << m.id << ") ";
        out << spell(*m.type) << " " << m.name;
        if (m.type->kind == Kind::Array)
          for (const auto d : m.type->dims) out << "[" << d << "]";
        out << ";\n";
      }
      out << "  };\n";
    }
    for (std::size_t i = 0; i < scope.size(); ++i) out << "}; ";
    if (!scope.empty()) out << "\n";
  }
};

// ---- parsing ----

struct Token {
  std::string text;
  bool ident = false;
  bool number = false;
};

std::vector<Token> tokenize(const std::string& s) {
  if (s.size() > kMaxIdlBytes)
    throw IdlError("IDL text of " + std::to_string(s.size()) + " bytes exceeds the limit of " + std::to_string(kMaxIdlBytes));
  std::vector<Token> tokens;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (s.compare(i, 2, "//") == 0) {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (s.compare(i, 2, "/*") == 0) {
      const auto e = s.find("*/", i + 2);
      if (e == std::string::npos) throw IdlError("unterminated comment");
      i = e + 2;
      continue;
    }
    if (c == '#') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }  // preprocessor lines
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      tokens.push_back({s.substr(i, j - i), true, false});
      i = j;
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '-' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
      std::size_t j = i + 1;
      while (j < s.size() && std::isalnum(static_cast<unsigned char>(s[j]))) ++j;
      tokens.push_back({s.substr(i, j - i), false, true});
      i = j;
      continue;
    }
    if (s.compare(i, 2, "::") == 0) {
      tokens.push_back({"::"});
      i += 2;
      continue;
    }
    tokens.push_back({std::string(1, c)});
    ++i;
  }
  return tokens;
}

struct Annotations {
  std::map<std::string, std::string> values;  // name -> argument ("" if none)
  bool has(const std::string& n) const { return values.count(n) != 0; }
};

class Parser {
 public:
  explicit Parser(const std::string& idl) : t_(tokenize(idl)) {}

  void parse_all() {
    while (i_ < t_.size()) definition();
  }

  TypePtr find(const std::string& scoped) const {
    std::string name = scoped.rfind("::", 0) == 0 ? scoped.substr(2) : scoped;
    auto it = types_.find(name);
    if (it == types_.end()) throw IdlError("type " + scoped + " is not defined in the IDL");
    return it->second;
  }

 private:
  const Token& peek() const {
    if (i_ >= t_.size()) throw IdlError("unexpected end of IDL");
    return t_[i_];
  }
  std::string next() {
    if (i_ >= t_.size()) throw IdlError("unexpected end of IDL");
    return t_[i_++].text;
  }
  void expect(const std::string& s) {
    const std::string got = next();
    if (got != s) throw IdlError("expected '" + s + "' but found '" + got + "'");
  }
  bool accept(const std::string& s) {
    if (i_ < t_.size() && t_[i_].text == s) {
      ++i_;
      return true;
    }
    return false;
  }
  std::uint32_t number() {
    const Token& tk = peek();
    if (!tk.number) throw IdlError("expected a number but found '" + tk.text + "'");
    ++i_;
    return to_uint32(tk.text);
  }
  static std::uint32_t to_uint32(const std::string& text) {
    std::size_t used = 0;
    unsigned long long v = 0;
    try {
      if (!text.empty() && text[0] == '-') throw std::invalid_argument("negative");
      v = std::stoull(text, &used, 0);
    } catch (const std::logic_error&) {
      throw IdlError("'" + text + "' is not an unsigned 32-bit number");
    }
    if (used != text.size() || v > 0xffffffffull) throw IdlError("'" + text + "' is not an unsigned 32-bit number");
    return static_cast<std::uint32_t>(v);
  }
  static std::int32_t to_int32(const std::string& text) {
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(text, &used, 0);
    } catch (const std::logic_error&) {
      throw IdlError("'" + text + "' is not a 32-bit number");
    }
    if (used != text.size() || v < INT32_MIN || v > INT32_MAX) throw IdlError("'" + text + "' is not a 32-bit number");
    return static_cast<std::int32_t>(v);
  }
  // Nesting (modules, sequences of sequences) is bounded: the text comes from outside.
  struct Nest {
    explicit Nest(int& d) : d_(d) {
      if (++d_ > kMaxIdlDepth) throw IdlError("IDL nested deeper than " + std::to_string(kMaxIdlDepth));
    }
    ~Nest() { --d_; }
    int& d_;
  };
  std::string scope_prefix() const {
    std::string p;
    for (const auto& s : scope_) p += s + "::";
    return p;
  }

  Annotations annotations() {
    Annotations a;
    while (accept("@")) {
      std::string name = next();
      std::string arg;
      if (accept("(")) {
        int depth = 1;
        while (depth) {
          const std::string tk = next();
          if (tk == "(")
            ++depth;
          else if (tk == ")") {
            if (--depth == 0) break;
          }
          arg += tk;
        }
      }
      a.values[name] = arg;
    }
    return a;
  }

  void definition() {
    const Nest nest(depth_);
    const Annotations a = annotations();
    const std::string kw = next();
    if (kw == "module") {
      scope_.push_back(next());
      expect("{");
      while (!accept("}")) definition();
      accept(";");
      scope_.pop_back();
    } else if (kw == "struct") {
      structure(a);
    } else if (kw == "enum") {
      enumeration(a);
    } else if (kw == "typedef") {
      TypePtr base = type_spec();
      const std::string name = next();
      types_[scope_prefix() + name] = dims(base);
      expect(";");
    } else if (kw == "const") {
      while (next() != ";") {}
    } else {
      throw IdlError("unsupported IDL construct '" + kw + "'");
    }
  }

  void structure(const Annotations& a) {
    auto t = std::make_shared<Type>();
    t->kind = Kind::Struct;
    t->name = scope_prefix() + next();
    t->extensibility = a.has("mutable") ? Extensibility::Mutable : a.has("appendable") ? Extensibility::Appendable : Extensibility::Final;
    if (a.has("extensibility")) {
      const auto& e = a.values.at("extensibility");
      t->extensibility = e == "MUTABLE" ? Extensibility::Mutable : e == "APPENDABLE" ? Extensibility::Appendable : Extensibility::Final;
    }
    if (accept(";")) return;  // forward declaration
    if (accept(":")) {
      const TypePtr base = resolve(scoped_name());
      t->members = base->members;
    }
    expect("{");
    std::uint32_t next_id = static_cast<std::uint32_t>(t->members.size());
    while (!accept("}")) {
      const Annotations ma = annotations();
      const TypePtr base = type_spec();
      for (;;) {
        Member m;
        m.name = next();
        m.type = dims(base);
        m.key = ma.has("key");
        m.optional = ma.has("optional");
        m.id = ma.has("id") ? to_uint32(ma.values.at("id")) : next_id;
        if (t->members.size() >= kMaxIdlMembers)
          throw IdlError("struct " + t->name + " has more than " + std::to_string(kMaxIdlMembers) + " members");
        next_id = m.id + 1;
        t->members.push_back(std::move(m));
        if (!accept(",")) break;
      }
      expect(";");
    }
    expect(";");
    types_[t->name] = t;
  }

  void enumeration(const Annotations& a) {
    auto t = std::make_shared<Type>();
    t->kind = Kind::Enum;
    t->name = scope_prefix() + next();
    if (a.has("bit_bound")) t->bit_bound = to_uint32(a.values.at("bit_bound"));
    if (t->bit_bound < 1 || t->bit_bound > 32) throw IdlError("enum " + t->name + ": @bit_bound must be 1..32");
    expect("{");
    std::int32_t value = 0;
    while (!accept("}")) {
      const Annotations ea = annotations();
      if (ea.has("value")) value = to_int32(ea.values.at("value"));
      if (t->enumerators.size() >= kMaxIdlMembers) throw IdlError("enum " + t->name + " has too many enumerators");
      t->enumerators.emplace_back(next(), value++);
      accept(",");
    }
    expect(";");
    types_[t->name] = t;
  }

  TypePtr dims(TypePtr base) {
    std::vector<std::uint32_t> d;
    while (accept("[")) {
      d.push_back(number());
      expect("]");
      if (d.size() > kMaxIdlDepth) throw IdlError("array with more than " + std::to_string(kMaxIdlDepth) + " dimensions");
    }
    return d.empty() ? base : array_of(std::move(base), std::move(d));
  }

  std::string scoped_name() {
    std::string n;
    if (accept("::")) n = "::";
    n += next();
    while (accept("::")) n += "::" + next();
    return n;
  }

  TypePtr resolve(const std::string& n) const {
    if (n.rfind("::", 0) == 0) return find(n);
    for (std::size_t k = scope_.size() + 1; k-- > 0;) {
      std::string p;
      for (std::size_t j = 0; j < k; ++j) p += scope_[j] + "::";
      auto it = types_.find(p + n);
      if (it != types_.end()) return it->second;
    }
    throw IdlError("type " + n + " is used before it is defined");
  }

  TypePtr type_spec() {
    const Nest nest(depth_);
    const std::string w = peek().text;
    static const std::map<std::string, Kind> simple = {
        {"boolean", Kind::Bool},   {"char", Kind::Char},   {"octet", Kind::Octet},  {"short", Kind::Int16},   {"float", Kind::Float32},
        {"double", Kind::Float64}, {"uint8", Kind::Octet}, {"int16", Kind::Int16},  {"uint16", Kind::UInt16}, {"int32", Kind::Int32},
        {"uint32", Kind::UInt32},  {"int64", Kind::Int64}, {"uint64", Kind::UInt64}};
    if (w == "unsigned") {
      ++i_;
      const std::string a = next();
      if (a == "short") return primitive(Kind::UInt16);
      if (a == "long") return accept("long") ? primitive(Kind::UInt64) : primitive(Kind::UInt32);
      throw IdlError("unsupported type 'unsigned " + a + "'");
    }
    if (w == "long") {
      ++i_;
      if (accept("double")) throw IdlError("long double is not supported");
      return accept("long") ? primitive(Kind::Int64) : primitive(Kind::Int32);
    }
    if (auto it = simple.find(w); it != simple.end()) {
      ++i_;
      return primitive(it->second);
    }
    if (w == "string") {
      ++i_;
      std::uint32_t bound = 0;
      if (accept("<")) {
        bound = number();
        expect(">");
      }
      return string_type(bound);
    }
    if (w == "sequence") {
      ++i_;
      expect("<");
      TypePtr e = type_spec();
      std::uint32_t bound = 0;
      if (accept(",")) bound = number();
      expect(">");
      return sequence_of(std::move(e), bound);
    }
    return resolve(scoped_name());
  }

  std::vector<Token> t_;
  std::size_t i_ = 0;
  std::vector<std::string> scope_;
  std::map<std::string, TypePtr> types_;
  int depth_ = 0;
};

}  // namespace

std::string emit_idl(const Type& root) {
  Emitter e;
  e.deps(root);
  return e.out.str();
}

TypePtr parse_idl(const std::string& idl, const std::string& root_name) {
  Parser p(idl);
  p.parse_all();
  return p.find(root_name);
}

}  // namespace pivot::tap
