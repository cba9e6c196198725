#include "pivot/dds/authority.hpp"

#include <algorithm>

namespace pivot::dds {

std::string command_partition(const std::string& lane) { return lane.empty() || lane == "a" ? kPrimaryPartition : kStandbyPartition; }

int command_rank(const std::vector<std::string>& writer_partitions) {
  int rank = 0;
  for (const std::string& p : writer_partitions) {
    if (p == kPrimaryPartition)
      rank = std::max(rank, 2);
    else if (p == kStandbyPartition)
      rank = std::max(rank, 1);
  }
  return rank;
}

bool heartbeat_authorized(const std::string& name, const std::vector<std::string>& writer_partitions) {
  return !name.empty() && std::find(writer_partitions.begin(), writer_partitions.end(), name) != writer_partitions.end();
}

const std::vector<std::string>& WriterPartitions::of(dds_entity_t reader, dds_instance_handle_t writer) {
  if (auto it = known_.find(writer); it != known_.end()) return it->second;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer);
  if (!ep) return unknown_;
  std::vector<std::string> names;
  uint32_t n = 0;
  char** ps = nullptr;
  if (dds_qget_partition(ep->qos, &n, &ps)) {
    for (uint32_t i = 0; i < n; ++i) {
      names.emplace_back(ps[i]);
      dds_free(ps[i]);
    }
    dds_free(ps);
  }
  if (names.empty()) names.emplace_back("");  // the default partition
  dds_builtintopic_free_endpoint(ep);
  if (known_.size() > 4096) known_.clear();  // bounded: writers come and go with restarts
  return known_[writer] = std::move(names);
}

}  // namespace pivot::dds
