// libFuzzer: a sample typed in for `pivot tap pub` (JSON or YAML text) against a type using
// every construct the encoder writes. Anything may be refused with a ValueTextError or an
// EncodeError; nothing may crash, hang or escape as another exception. A sample that encodes
// decodes back to the same value, in XCDR1 and XCDR2.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "pivot/tap/cdr_decode.hpp"
#include "pivot/tap/cdr_encode.hpp"
#include "pivot/tap/idl_text.hpp"
#include "pivot/tap/value_text.hpp"

namespace {
const char* kIdl = R"(
module demo {
  @bit_bound(8) enum Cmd { RESET, PAUSE, @value(7) PUSH };
  @final struct V { double x; double y; double z; };
  @appendable struct Item { @key long id; string<8> tag; sequence<V, 4> path; Cmd cmd; };
  @mutable struct Opts { @id(3) short a; @id(9) string note; @optional double scale; };
  @final struct R { unsigned long long seq; Cmd command; char name[4]; double force[2][3]; boolean on; octet raw;
                    sequence<Item> items; Opts opts; long long big; unsigned short small; };
};
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pivot::tap;
  static const TypePtr roots[] = {parse_idl(kIdl, "demo::R"), parse_idl(kIdl, "demo::Item"), parse_idl(kIdl, "demo::Opts")};
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const TypePtr& t : roots) {
    Value v;
    try {
      v = value_from_text(text, *t);
    } catch (const ValueTextError&) {
      continue;
    }
    const std::string json = to_json(v);
    for (int version : {1, 2}) {
      try {
        const auto bytes = encode_sample(v, *t, version);
        if (to_json(decode_sample(bytes, *t)) != json) std::abort();  // the round trip must hold
      } catch (const EncodeError&) {}
    }
  }
  return 0;
}
