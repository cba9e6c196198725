#pragma once
// Authority bound to identities (docs/security.md, "Authority"): who may drive the joints and
// whose heartbeat a ServiceStatus is come from the DDS partition a writer matched in, never
// from a field or a QoS number the writer fills in. `pivot keys init` grants each partition
// only to the identities deploy/launch/topics.yaml names for it ("JointCommand@primary",
// "ServiceStatus@mpc"), and DDS Security checks the grant both where the writer is created and
// where a remote writer is matched. Without security (--insecure) any program may write in any
// partition: the partitions then only keep the lanes apart.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <dds/dds.h>

namespace pivot::dds {

// The JointCommand partitions: the primary lane's controller writes in the first, a standby
// lane's in the second (command_partition). The plant reads both and ranks by partition.
inline constexpr const char* kPrimaryPartition = "primary";
inline constexpr const char* kStandbyPartition = "standby";

// The authority partition of a controller of `lane` ("" or "a": the primary lane).
std::string command_partition(const std::string& lane);

// A JointCommand writer's rank from the partitions it writes in: 2 primary, 1 standby, 0 none
// of them (unranked: the plant refuses it). The plant obeys the highest rank that is live
// (pivot::SourceArbitration).
int command_rank(const std::vector<std::string>& writer_partitions);

// True when a heartbeat naming service `name` came from a writer in the partition of that
// name (the partition ServiceStatus of `name` is granted in).
bool heartbeat_authorized(const std::string& name, const std::vector<std::string>& writer_partitions);

// The partitions each writer matched by a reader declared (discovery data, checked against the
// writer's permissions by DDS Security), by publication handle, looked up once per writer.
// Also the writer's id for arbitration: its GUID folded to 64 bits, the same in every process
// that matches it (a publication handle is local to one process; the plant's second intake, a
// relay process, must name a writer as the plant does).
class WriterPartitions {
 public:
  // Empty when the writer's discovery data is not (yet) known: a sample may beat it.
  const std::vector<std::string>& of(dds_entity_t reader, dds_instance_handle_t writer);
  // The writer's GUID folded to 64 bits; its publication handle while its discovery data is unknown.
  std::uint64_t id(dds_entity_t reader, dds_instance_handle_t writer);

 private:
  struct Known {
    std::vector<std::string> partitions;
    std::uint64_t id = 0;
  };
  const Known* lookup(dds_entity_t reader, dds_instance_handle_t writer);
  std::map<dds_instance_handle_t, Known> known_;
  std::vector<std::string> unknown_;
};

}  // namespace pivot::dds
