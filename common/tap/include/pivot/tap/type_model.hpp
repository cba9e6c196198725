#pragma once
// A runtime description of an IDL type, built from the XTypes TypeObject that a DDS writer
// publishes (pivot/dds/type_objects.hpp) or from OMG IDL text stored in a recording (idl_text.hpp). It is
// what the CDR decoder walks; aliases are resolved away.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pivot::tap {

enum class Kind { Bool, Char, Octet, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64, String, Enum, Struct, Sequence, Array };
enum class Extensibility { Final, Appendable, Mutable };

struct Type;
using TypePtr = std::shared_ptr<const Type>;

struct Member {
  std::string name;
  TypePtr type;
  bool key = false;
  bool optional = false;
  std::uint32_t id = 0;  // member id (used by mutable types)
};

struct Type {
  Kind kind = Kind::Int32;
  std::string name;  // scoped name ("pivot::msg::SensorState") of structs and enums
  Extensibility extensibility = Extensibility::Final;
  std::vector<Member> members;                                    // Struct (base members first)
  std::vector<std::pair<std::string, std::int32_t>> enumerators;  // Enum
  std::uint32_t bit_bound = 32;                                   // Enum
  TypePtr element;                                                // Sequence, Array
  std::vector<std::uint32_t> dims;                                // Array
  std::uint32_t bound = 0;                                        // Sequence, String (0: unbounded)
};

TypePtr primitive(Kind k);
TypePtr string_type(std::uint32_t bound);
TypePtr sequence_of(TypePtr element, std::uint32_t bound);
TypePtr array_of(TypePtr element, std::vector<std::uint32_t> dims);

// Primitive in the XCDR2 sense (no DHEADER in front of collections of it): bool, char, octet,
// integers, floats and enums.
bool is_primitive(const Type& t);
// Size in bytes of a primitive (enums by bit bound, XCDR2 rules for version 2).
std::size_t primitive_size(const Type& t, int xcdr_version);
// True if any member on a path of struct members carries @key.
bool has_key(const Type& t);
// The IDL spelling of a primitive ("unsigned long long", ...).
const char* idl_name(Kind k);

}  // namespace pivot::tap
