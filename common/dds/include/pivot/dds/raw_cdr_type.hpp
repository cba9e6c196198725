#pragma once
// A Cyclone DDS sertype whose samples are serialized bytes (encapsulation header included):
// `pivot tap` reads any topic with it (dds_takecdr hands out the bytes as received) and
// writes recorded samples back unchanged (`pivot tap replay`). It carries no XTypes type
// information, so remote endpoints match it by type name (XTypes 7.6.3.4.2); the type itself
// is learnt separately from the writers' TypeObjects (type_objects.hpp).
#include <dds/dds.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pivot::tap {

// A new sertype named type_name (e.g. "pivot::msg::SensorState"); ownership passes to the
// topic created from it with dds_create_topic_sertype. `keyed` must match the real type
// (Cyclone matches keyed endpoints only with keyed ones). Key fields are not extracted: all
// samples of a keyed topic land in one instance, which is why tap readers keep all history.
struct ddsi_sertype* make_raw_cdr_type(const std::string& type_name, bool keyed);
// A serdata of `type` holding `bytes` as they are, for dds_writecdr (which takes the reference).
// The bytes of any serdata of this type: raw_cdr_bytes.
struct ddsi_serdata* make_raw_cdr_sample(const struct ddsi_sertype* type, const std::vector<std::uint8_t>& bytes, dds_time_t source_time);

const std::vector<std::uint8_t>& raw_cdr_bytes(const struct ddsi_serdata* sample);

}  // namespace pivot::tap
