#include "pivot/dds/authority.hpp"

#include <algorithm>
#include <cstring>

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

const WriterPartitions::Known* WriterPartitions::lookup(dds_entity_t reader, dds_instance_handle_t writer) {
  if (auto it = known_.find(writer); it != known_.end()) return &it->second;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer);
  if (!ep) return nullptr;
  Known k;
  uint32_t n = 0;
  char** ps = nullptr;
  if (dds_qget_partition(ep->qos, &n, &ps)) {
    for (uint32_t i = 0; i < n; ++i) {
      k.partitions.emplace_back(ps[i]);
      dds_free(ps[i]);
    }
    dds_free(ps);
  }
  if (k.partitions.empty()) k.partitions.emplace_back("");  // the default partition
  std::uint64_t hi = 0, lo = 0;
  std::memcpy(&hi, ep->key.v, 8);
  std::memcpy(&lo, ep->key.v + 8, 8);
  k.id = hi ^ (lo * 0x9e3779b97f4a7c15ull);
  dds_builtintopic_free_endpoint(ep);
  if (known_.size() > 4096) known_.clear();  // bounded: writers come and go with restarts
  return &(known_[writer] = std::move(k));
}

const std::vector<std::string>& WriterPartitions::of(dds_entity_t reader, dds_instance_handle_t writer) {
  const Known* k = lookup(reader, writer);
  return k ? k->partitions : unknown_;
}

std::uint64_t WriterPartitions::id(dds_entity_t reader, dds_instance_handle_t writer) {
  const Known* k = lookup(reader, writer);
  return k ? k->id : writer;
}

}  // namespace pivot::dds
