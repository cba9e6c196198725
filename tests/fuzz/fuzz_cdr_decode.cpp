// libFuzzer: a serialized sample against a type, both from outside (a recording's schema and
// message). Input: u16 length of the IDL text (little-endian), the IDL text (root type R), the
// sample (encapsulation header included). Refusals are CdrError or IdlError; nothing else.
#include <cstdint>
#include <span>
#include <string>

#include "pivot/tap/cdr_decode.hpp"
#include "pivot/tap/idl_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t n = std::min<std::size_t>(size - 2, data[0] | (data[1] << 8));
  const std::string idl(reinterpret_cast<const char*>(data + 2), n);
  const std::span<const std::uint8_t> sample(data + 2 + n, size - 2 - n);
  pivot::tap::TypePtr type;
  try {
    type = pivot::tap::parse_idl(idl, "R");
  } catch (const pivot::tap::IdlError&) {
    return 0;
  }
  try {
    const pivot::tap::Value v = pivot::tap::decode_sample(sample, *type);
    std::vector<std::pair<std::string, std::string>> cols;
    pivot::tap::flatten(v, "", cols);
    (void)pivot::tap::to_json(v);
  } catch (const pivot::tap::CdrError&) {}
  return 0;
}
