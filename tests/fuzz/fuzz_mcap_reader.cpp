// libFuzzer: an MCAP file. Refusals are mcap::Error; a file cut short is read up to its last
// complete record. Schemas that parse decode the messages of their channels, as export does.
#include <cstdint>
#include <map>
#include <span>

#include "pivot/tap/cdr_decode.hpp"
#include "pivot/tap/idl_text.hpp"
#include "pivot/tap/mcap.hpp"

using namespace pivot::tap;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::map<std::uint16_t, mcap::Schema> schemas;
  std::map<std::uint16_t, TypePtr> types;
  mcap::Handlers h;
  h.schema = [&](const mcap::Schema& s) { schemas[s.id] = s; };
  h.channel = [&](const mcap::Channel& c) {
    auto it = schemas.find(c.schema_id);
    if (it == schemas.end()) return;
    try {
      types[c.id] = parse_idl(it->second.data, it->second.name);
    } catch (const IdlError&) {}
  };
  h.message = [&](const mcap::Message& m) {
    auto it = types.find(m.channel_id);
    if (it == types.end()) return;
    try {
      (void)to_json(decode_sample(m.data, *it->second));
    } catch (const CdrError&) {}
  };
  try {
    mcap::read_bytes(std::span<const std::uint8_t>(data, size), h);
  } catch (const mcap::Error&) {}
  return 0;
}
