#pragma once
// Encoding of one sample (a Value shaped like its type, e.g. from value_text.hpp) into
// serialized DDS data, encapsulation header included, little endian: plain CDR (XCDR1, final
// and appendable types) or XCDR2 (final, appendable with DHEADER, mutable with EMHEADERs,
// optional members). The inverse of decode_sample (cdr_decode.hpp); `pivot tap pub` writes it.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "pivot/tap/type_model.hpp"
#include "pivot/tap/value.hpp"

namespace pivot::tap {

struct EncodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws EncodeError when the value does not fit the type (a missing or extra member, a wrong
// kind, a string or sequence beyond its bound, an array of the wrong length, a value out of
// its integer range, an enumerator the enum does not have), when the type nests deeper than
// kMaxCdrDepth, or for what XCDR1 cannot hold (mutable types, optional members).
std::vector<std::uint8_t> encode_sample(const Value& v, const Type& type, int xcdr_version);

}  // namespace pivot::tap
