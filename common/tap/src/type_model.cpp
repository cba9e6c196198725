#include "pivot/tap/type_model.hpp"

namespace pivot::tap {

TypePtr primitive(Kind k) {
  auto t = std::make_shared<Type>();
  t->kind = k;
  return t;
}

TypePtr string_type(std::uint32_t bound) {
  auto t = std::make_shared<Type>();
  t->kind = Kind::String;
  t->bound = bound;
  return t;
}

TypePtr sequence_of(TypePtr element, std::uint32_t bound) {
  auto t = std::make_shared<Type>();
  t->kind = Kind::Sequence;
  t->element = std::move(element);
  t->bound = bound;
  return t;
}

TypePtr array_of(TypePtr element, std::vector<std::uint32_t> dims) {
  auto t = std::make_shared<Type>();
  t->kind = Kind::Array;
  t->element = std::move(element);
  t->dims = std::move(dims);
  return t;
}

bool is_primitive(const Type& t) {
  switch (t.kind) {
    case Kind::String:
    case Kind::Struct:
    case Kind::Sequence:
    case Kind::Array: return false;
    default: return true;
  }
}

std::size_t primitive_size(const Type& t, int xcdr_version) {
  switch (t.kind) {
    case Kind::Bool:
    case Kind::Char:
    case Kind::Octet: return 1;
    case Kind::Int16:
    case Kind::UInt16: return 2;
    case Kind::Int32:
    case Kind::UInt32:
    case Kind::Float32: return 4;
    case Kind::Int64:
    case Kind::UInt64:
    case Kind::Float64: return 8;
    case Kind::Enum:
      if (xcdr_version == 2) return t.bit_bound <= 8 ? 1 : t.bit_bound <= 16 ? 2 : 4;
      return 4;
    default: return 0;
  }
}

bool has_key(const Type& t) {
  if (t.kind != Kind::Struct) return false;
  for (const auto& m : t.members)
    if (m.key) return true;
  return false;
}

const char* idl_name(Kind k) {
  switch (k) {
    case Kind::Bool: return "boolean";
    case Kind::Char: return "char";
    case Kind::Octet: return "octet";
    case Kind::Int16: return "short";
    case Kind::UInt16: return "unsigned short";
    case Kind::Int32: return "long";
    case Kind::UInt32: return "unsigned long";
    case Kind::Int64: return "long long";
    case Kind::UInt64: return "unsigned long long";
    case Kind::Float32: return "float";
    case Kind::Float64: return "double";
    case Kind::String: return "string";
    default: return "";
  }
}

}  // namespace pivot::tap
