#include "pivot/dds/dds.hpp"

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>

#include "pivot/dds/authority.hpp"
#include "pivot/dds/security.hpp"
#include "pivot/realtime/cpu_placement.hpp"
#include "pivot/log.hpp"

#ifndef PIVOT_DEFAULT_DDS_CONFIG
#define PIVOT_DEFAULT_DDS_CONFIG "deploy/dds/loopback.xml"
#endif

namespace pivot::dds {

std::string ensure_loopback_config() {
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri && *uri) return uri;
  std::string path = PIVOT_DEFAULT_DDS_CONFIG;
  if (const char* p = std::getenv("PIVOT_DDS_CONFIG"); p && *p) path = p;
  if (!std::filesystem::exists(path))
    throw std::runtime_error("loopback DDS config " + path + " not found; refusing to start DDS with default (multicast) settings");
  const std::string uri = "file://" + std::filesystem::absolute(path).string();
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  return uri;
}

int domain_from_env(int fallback) {
  if (const char* d = std::getenv("PIVOT_DOMAIN"); d && *d) {
    char* end = nullptr;
    const long v = std::strtol(d, &end, 10);
    if (*end != '\0' || v < 0 || v > 232) throw std::runtime_error(std::string("PIVOT_DOMAIN must be 0..232, got '") + d + "'");
    return static_cast<int>(v);
  }
  return fallback;
}

namespace qos {
Qos stream() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  return q;
}
Qos partitioned(const Qos& base, const std::vector<std::string>& partitions) {
  Qos q(base);
  std::vector<const char*> names;
  for (const std::string& n : partitions) names.push_back(n.c_str());
  dds_qset_partition(q.get(), static_cast<uint32_t>(names.size()), names.data());
  return q;
}
Qos command_stream_writer(const std::string& partition, double liveliness_lease_s, std::int32_t declared_strength) {
  Qos q = partitioned(stream(), {partition});
  if (declared_strength != 0) dds_qset_ownership_strength(q.get(), declared_strength);
  dds_qset_ownership(q.get(), DDS_OWNERSHIP_SHARED);  // the plant arbitrates itself (pivot::SourceArbitration)
  // Asserted by each command written, so it costs no message of its own: an automatic lease
  // has the writer's participant send a liveliness message to every participant of the domain
  // at a fraction of the lease (docs/operations.md "The liveliness lease that cost the standby lane").
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_MANUAL_BY_TOPIC, static_cast<dds_duration_t>(liveliness_lease_s * 1e9));
  return q;
}
Qos command_stream_reader(int depth) { return command_stream_reader(depth, {kPrimaryPartition, kStandbyPartition}); }
Qos command_stream_reader(int depth, const std::vector<std::string>& partitions) {
  Qos q = partitioned(stream(), partitions);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_ownership(q.get(), DDS_OWNERSHIP_SHARED);
  return q;
}
Qos command_stream_watcher(int depth) {
  Qos q = partitioned(stream(), {"*"});
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_ownership(q.get(), DDS_OWNERSHIP_SHARED);
  return q;
}
Qos stream_history(int depth) {
  Qos q = stream();
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  return q;
}
Qos monitor() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  return q;
}
Qos command() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(500));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q.get(), kCommandQueueDepth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}
Qos command_reader() { return command(); }
Qos status() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}
Qos status_writer(const std::string& name) { return partitioned(status(), {name}); }
Qos status_reader() { return partitioned(status(), {"*"}); }
}  // namespace qos

std::uint64_t rejected_samples(dds_entity_t reader) {
  dds_sample_rejected_status_t s{};
  dds_get_sample_rejected_status(reader, &s);
  return s.total_count;
}

Participant::Participant(int domain) : domain_(domain) {
  ensure_loopback_config();
  const std::optional<SecurityIdentity> id = security_identity_from_env();
  if (!id && !insecure_allowed()) throw std::runtime_error(no_identity_error(domain));
  if (!id) {
    static bool warned = false;  // once per process, at every start
    if (!warned)
      log::warn("INSECURE: DDS Security is off ($PIVOT_INSECURE=1): any program on domain ", domain,
                " may read every topic and command the robot");
    warned = true;
  }
  Qos q;
  if (id) set_security_properties(q.get(), *id);
  const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(domain), q.get(), nullptr);
  if (p < 0 && id)
    throw DdsError("create participant on domain " + std::to_string(domain) + " as identity '" + id->name + "' of " + id->keystore +
                       " (refused by DDS Security? `deploy/pivot keys check " + id->name + "` says why)",
                   p);
  if (p < 0) throw DdsError("create participant on domain " + std::to_string(domain), p);
  e_ = Entity(p);
  identity_ = id ? id->name : "";
  // DDS Security's handshake thread, made by a SCHED_FIFO service's thread, inherits its policy:
  // back to the normal scheduler (pivot/realtime/cpu_placement.hpp; the heartbeat looks again).
  for (const std::string& line : keep_off_fifo().applied) log::info("placement: ", line);
  if (id) log::info("DDS Security: participant on domain ", domain, " as identity '", id->name, "' of ", id->keystore);
}

Participant Participant::isolated(int domain) {
  static std::set<int> created;  // this process's isolated domains
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  if (!created.count(domain)) {
    const char* config =
        "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
        "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>none</ParticipantIndex></Discovery>"
        "</Domain></CycloneDDS>";
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain), config);
    if (d < 0) throw DdsError("create the isolated domain " + std::to_string(domain) + " (in use in this process already?)", d);
    created.insert(domain);
  }
  const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (p < 0) throw DdsError("create a participant on the isolated domain " + std::to_string(domain), p);
  return Participant(domain, p);
}

Topic::Topic(const Participant& p, const dds_topic_descriptor_t* desc, const std::string& name, const Qos& q) : name_(name) {
  const dds_entity_t t = dds_create_topic(p.get(), desc, name.c_str(), q.get(), nullptr);
  if (t < 0) throw DdsError("create topic " + name, t);
  e_ = Entity(t);
}

}  // namespace pivot::dds
