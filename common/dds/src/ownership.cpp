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

std::vector<std::int32_t> writer_strengths(const Participant& p, const std::string& topic, std::chrono::milliseconds wait) {
  const dds_entity_t r = dds_create_reader(p.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (r < 0) throw DdsError("read DCPSPublication", r);
  std::this_thread::sleep_for(wait);
  std::vector<std::int32_t> out;
  for (;;) {
    void* raw[32] = {};
    dds_sample_info_t info[32];
    const dds_return_t n = dds_take(r, raw, info, 32, 32);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data || info[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(raw[i]);
      std::int32_t s = 0;
      if (topic == ep->topic_name) out.push_back(dds_qget_ownership_strength(ep->qos, &s) ? s : 0);
    }
    dds_return_loan(r, raw, n);
    if (n < 32) break;
  }
  dds_delete(r);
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

bool ambiguous_owner(const std::vector<WriterInfo>& writers) {
  if (writers.size() < 2) return false;
  std::int32_t top = writers[0].strength;
  for (const auto& w : writers) top = std::max(top, w.strength);
  int at_top = 0;
  for (const auto& w : writers) at_top += w.strength == top;
  return at_top > 1;
}

WriterConflictWatch::Change WriterConflictWatch::check(dds_entity_t reader) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < period_) return Change::None;
  last_ = now;
  const auto w = matched_writers(reader);
  writers_ = static_cast<std::uint32_t>(w.size());
  const bool conflict = ambiguous_owner(w);
  const Change c = conflict == conflict_ ? Change::None : conflict ? Change::Began : Change::Ended;
  conflict_ = conflict;
  return c;
}

}  // namespace pivot::dds
