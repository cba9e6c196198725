// libFuzzer: OMG IDL text as found in an MCAP schema record. Anything may be refused with an
// IdlError; nothing may crash, hang or escape as another exception. A type that parses is
// emitted and parsed again (the round trip export relies on).
#include <cstdint>
#include <string>

#include "pivot/tap/idl_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string idl(reinterpret_cast<const char*>(data), size);
  // The root is the last word before the final "};" or "R" (the seeds' root).
  for (const char* root : {"R", "demo::R", "pivot::msg::SensorState"}) {
    try {
      const pivot::tap::TypePtr t = pivot::tap::parse_idl(idl, root);
      const std::string again = pivot::tap::emit_idl(*t);
      pivot::tap::parse_idl(again, t->name.empty() ? root : t->name);
    } catch (const pivot::tap::IdlError&) {}
  }
  return 0;
}
