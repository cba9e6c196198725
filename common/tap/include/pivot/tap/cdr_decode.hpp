#pragma once
// Decoding of one serialized DDS sample (encapsulation header + body) against a runtime type:
// plain CDR (XCDR1, final and appendable types) and XCDR2 (final, appendable with DHEADER,
// mutable with EMHEADERs, optional members), both byte orders. XCDR1 parameter lists
// (PL_CDR, mutable types in XCDR1) are rejected with an error.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "pivot/tap/type_model.hpp"
#include "pivot/tap/value.hpp"

namespace pivot::tap {

struct CdrError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bounds on what a sample and its (untrusted) type may ask of the decoder.
constexpr int kMaxCdrDepth = 64;                      // nested types
constexpr std::uint64_t kMaxEmptyElements = 1 << 20;  // elements of a type that takes no bytes

struct Encapsulation {
  std::uint16_t id = 0;  // 0x0000 CDR_BE ... 0x000b PL_CDR2_LE
  bool little_endian = true;
  int xcdr_version = 1;
  bool parameter_list = false;
};

// Reads the 4-byte encapsulation header; throws CdrError on an unknown representation.
Encapsulation encapsulation_of(std::span<const std::uint8_t> sample);
// Decodes a whole sample (header included); throws CdrError on truncated or malformed data,
// types nested deeper than kMaxCdrDepth and collections longer than the bytes left could hold.
Value decode_sample(std::span<const std::uint8_t> sample, const Type& type);

}  // namespace pivot::tap
