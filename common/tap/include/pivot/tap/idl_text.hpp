#pragma once
// OMG IDL text of a runtime type, as stored in MCAP schema records (encoding "omgidl") so
// Foxglove and other readers can decode the recording, and the parser that turns such text
// back into a runtime type for `pivot tap export`. The parser reads the subset that
// emit_idl writes plus typedefs and plain comments: modules, structs (@final, @appendable,
// @mutable, @key, @optional, @id), enums (@bit_bound, @value), arrays, sequences, strings.
#include <stdexcept>
#include <string>

#include "pivot/tap/type_model.hpp"

namespace pivot::tap {

struct IdlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bounds on IDL text from outside (a recording's schema records).
constexpr std::size_t kMaxIdlBytes = 1 << 20;
constexpr int kMaxIdlDepth = 32;  // nested modules, sequences, array dimensions
constexpr std::size_t kMaxIdlMembers = 4096;

// IDL text defining `root` and every struct and enum it uses, dependencies first.
std::string emit_idl(const Type& root);
// The type called `root_name` ("pivot::msg::SensorState") in `idl`; throws IdlError on
// anything malformed or beyond the bounds above.
TypePtr parse_idl(const std::string& idl, const std::string& root_name);

}  // namespace pivot::tap
