#pragma once
// A sample typed in by a user (`pivot tap pub TOPIC TEXT`): JSON or YAML text read against the
// topic's runtime type, giving a Value that encode_sample can serialize. Members left out take
// their zero value (0, false, "", the first enumerator, empty sequences), as `ros2 topic pub`
// does; an enum takes its enumerator's name or number; a char a one-character string.
#include <stdexcept>
#include <string>

#include "pivot/tap/type_model.hpp"
#include "pivot/tap/value.hpp"

namespace pivot::tap {

struct ValueTextError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bounds on text from outside.
constexpr std::size_t kMaxValueTextBytes = 1 << 20;
constexpr int kMaxValueTextDepth = 64;

// Throws ValueTextError naming the member path ("push_force[3]") on text that is not JSON or
// YAML, a member the type does not have, a value of the wrong kind or out of range, more
// elements than a bound or array allows, or input beyond the bounds above.
Value value_from_text(const std::string& text, const Type& type);
// The zero value of a type (every member present).
Value zero_value(const Type& type);

}  // namespace pivot::tap
