#include "pivot/dds/ownership.hpp"

#include <algorithm>
#include <thread>

namespace pivot::dds {

std::vector<WriterInfo> matched_writers(dds_entity_t reader) {
  std::vector<WriterInfo> out;
  dds_instance_handle_t handles[16];
  const dds_return_t n = dds_get_matched_publications(reader, handles, 16);
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 16); ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, handles[i]);
    if (!ep) continue;
    WriterInfo w;
    w.handle = handles[i];
    dds_ownership_kind_t kind;
    w.exclusive = dds_qget_ownership(ep->qos, &kind) && kind == DDS_OWNERSHIP_EXCLUSIVE;
    std::int32_t s = 0;
    if (dds_qget_ownership_strength(ep->qos, &s)) w.strength = s;
    dds_builtintopic_free_endpoint(ep);
    out.push_back(w);
  }
  return out;
}

std::int32_t WriterStrengths::of(dds_entity_t reader, dds_instance_handle_t writer) {
  if (auto it = known_.find(writer); it != known_.end()) return it->second;
  std::int32_t strength = 0;
  if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer)) {
    if (!dds_qget_ownership_strength(ep->qos, &strength)) strength = 0;
    dds_builtintopic_free_endpoint(ep);
    known_[writer] = strength;  // cached only once known (a sample may beat its writer's discovery data)
  }
  return strength;
}

bool WriterCount::check(dds_entity_t reader) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < period_) return false;
  last_ = now;
  const auto n = static_cast<std::uint32_t>(matched_writers(reader).size());
  const bool changed = n != writers_;
  writers_ = n;
  return changed;
}

}  // namespace pivot::dds
