#pragma once
// The one place outside services/ and tools that includes Cyclone DDS: RAII wrappers for
// participants, topics, readers and writers of Pivot's generated C types, the QoS profiles of
// docs/architecture.md, and the loopback-only default configuration.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pivot::dds {

struct DdsError : std::runtime_error {
  DdsError(const std::string& what, dds_return_t rc) : std::runtime_error(what + ": " + dds_strretcode(rc)), code(rc) {}
  dds_return_t code;  // e.g. DDS_RETCODE_NOT_ALLOWED_BY_SECURITY
};

// Sets CYCLONEDDS_URI to the project's loopback-only config unless the user set it; returns the
// config in force. Must run before the first participant is created.
std::string ensure_loopback_config();
// Domain id from $PIVOT_DOMAIN if set, else `fallback`.
int domain_from_env(int fallback);

// Owning handle of any DDS entity (deleted with its children).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      e_ = std::exchange(o.e_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return e_; }
  void reset() {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }

 private:
  dds_entity_t e_ = 0;
};

// Owning QoS object.
class Qos {
 public:
  Qos() : q_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(q_); }
  Qos(const Qos& o) : q_(dds_create_qos()) { dds_copy_qos(q_, o.q_); }
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

namespace qos {
// 1 kHz streams (SensorState, GroundTruth, RobotState, JointCommand, ...): reliable on the
// writer side (lossless on loopback, needed by lockstep), keep-last-1 so a slow reader only
// ever sees the newest sample and never blocks the writer.
Qos stream();
// Reader side of a stream that must see every sample (recorders, tests): keep-last-depth.
Qos stream_history(int depth);
// Best-effort keep-last-1 variant for readers that only monitor a stream (tools, plots).
Qos monitor();
// Commands that must not be lost (SimControl, parameter changes): reliable, keep-all, with
// resource limits so a flood cannot grow a queue without bound: a writer that outruns the
// reader is held back by reliability; what a reader cannot hold is rejected and counted
// (rejected_samples).
constexpr int kCommandQueueDepth = 64;
Qos command();
Qos command_reader();
// JointCommand, the one topic with several candidate writers: SHARED ownership and a
// liveliness lease asserted by each command (manual by topic: a writer that has written
// nothing for the lease is not alive to DDS tools; nothing decides by it). Who may drive the joints is bound to identities, not to a number
// a writer declares: a controller writes in its lane's authority partition (command_partition:
// "primary" or "standby"), DDS Security grants each partition to the identities topics.yaml
// names, and the plant ranks a writer by the partition it matched in (pivot/dds/authority.hpp,
// docs/security.md "Authority"). A declared ownership strength (`declared_strength`, shown to
// DDS tools) is ignored.
Qos command_stream_writer(const std::string& partition, double liveliness_lease_s, std::int32_t declared_strength = 0);
// The plant's side: keep-last-depth, both authority partitions.
// JointCommand as a plant reads it: both lanes' partitions, or the ones given (authority.hpp).
Qos command_stream_reader(int depth = 1);
Qos command_stream_reader(int depth, const std::vector<std::string>& partitions);
// A reader of JointCommand that only watches (monitor, tests): every partition.
Qos command_stream_watcher(int depth = 1);
// Heartbeats (ServiceStatus): reliable, keep-last-1 per key, transient-local so a late
// joiner sees every service's last state. Topic QoS.
Qos status();
// A heartbeat writer for service `name`: in the partition of that name, which DDS Security
// grants only to that service's identity; the supervisor accepts a heartbeat named N only
// from a writer in partition N (heartbeat_authorized).
Qos status_writer(const std::string& name);
// A heartbeat reader: every partition.
Qos status_reader();
// `base` with its publisher's / subscriber's partitions set (the implicit publisher or
// subscriber takes them from the writer's / reader's QoS).
Qos partitioned(const Qos& base, const std::vector<std::string>& partitions);
}  // namespace qos

class Participant {
 public:
  // Secured with the identity of $PIVOT_IDENTITY / $PIVOT_KEYS if set (pivot/dds/security.hpp).
  explicit Participant(int domain);
  // A participant no other process can discover or reach, on `domain` of this process alone
  // (created here from a configuration without discovery: loopback, no multicast, no peers,
  // ParticipantIndex none). For Cyclone's own decoding of recorded samples inside one process
  // (pivot view FILE.mcap: the recording written and read back in the bridge). Unsecured:
  // nothing outside the process reaches it. The domain must not be in use in this process yet
  // (other isolated participants on it are fine).
  static Participant isolated(int domain);
  dds_entity_t get() const { return e_.get(); }
  int domain() const { return domain_; }
  const std::string& identity() const { return identity_; }  // "" unsecured

 private:
  Participant(int domain, dds_entity_t created) : e_(created), domain_(domain) {}
  Entity e_;
  int domain_;
  std::string identity_;
};

// Topic of a generated type T with descriptor desc.
class Topic {
 public:
  Topic(const Participant& p, const dds_topic_descriptor_t* desc, const std::string& name, const Qos& q);
  dds_entity_t get() const { return e_.get(); }
  const std::string& name() const { return name_; }

 private:
  Entity e_;
  std::string name_;
};

template <class T>
class Writer {
 public:
  Writer(const Participant& p, const Topic& t, const Qos& q) : e_(dds_create_writer(p.get(), t.get(), q.get(), nullptr)) {
    if (e_.get() < 0) throw DdsError("create writer on " + t.name(), e_.get());
  }
  void write(const T& sample) const {
    const dds_return_t rc = dds_write(e_.get(), &sample);
    if (rc < 0) throw DdsError("write", rc);
  }
  // Number of matched readers.
  std::uint32_t matched() const {
    dds_publication_matched_status_t s{};
    dds_get_publication_matched_status(e_.get(), &s);
    return s.current_count;
  }
  dds_entity_t get() const { return e_.get(); }

 private:
  Entity e_;
};

template <class T>
class Reader {
 public:
  Reader(const Participant& p, const Topic& t, const Qos& q) : e_(dds_create_reader(p.get(), t.get(), q.get(), nullptr)) {
    if (e_.get() < 0) throw DdsError("create reader on " + t.name(), e_.get());
    waitset_ = Entity(dds_create_waitset(p.get()));
    const dds_entity_t cond = dds_create_readcondition(e_.get(), DDS_ANY_STATE);
    dds_waitset_attach(waitset_.get(), cond, 0);  // the condition is a child of the reader
  }
  // Takes the next valid sample if any (the types are flat: no loans needed).
  std::optional<T> take() const {
    dds_sample_info_t info;
    return take(info);
  }
  // The same, with its sample info (publication_handle: the writer).
  std::optional<T> take(dds_sample_info_t& info) const {
    T sample{};
    void* ptrs[1] = {&sample};
    for (;;) {
      const dds_return_t n = dds_take(e_.get(), ptrs, &info, 1, 1);
      if (n < 0) throw DdsError("take", n);
      if (n == 0) return std::nullopt;
      if (info.valid_data) return sample;
    }
  }
  // Blocks until data is available or the timeout passes; true if data is available.
  bool wait(std::chrono::nanoseconds timeout) const;
  std::uint32_t matched() const {
    dds_subscription_matched_status_t s{};
    dds_get_subscription_matched_status(e_.get(), &s);
    return s.current_count;
  }
  dds_entity_t get() const { return e_.get(); }

 private:
  Entity e_;
  Entity waitset_;  // triggers while the reader holds any sample
};

template <class T>
bool Reader<T>::wait(std::chrono::nanoseconds timeout) const {
  return dds_waitset_wait(waitset_.get(), nullptr, 0, timeout.count()) > 0;
}

// Waits for data on any of several readers.
class WaitSet {
 public:
  explicit WaitSet(const Participant& p) : ws_(dds_create_waitset(p.get())) {}
  template <class T>
  void attach(const Reader<T>& r) {
    attach_entity(r.get());
  }
  void attach_entity(dds_entity_t reader) {
    const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
    dds_waitset_attach(ws_.get(), cond, 0);
    conditions_.emplace_back(cond);
  }
  bool wait(std::chrono::nanoseconds timeout) const { return dds_waitset_wait(ws_.get(), nullptr, 0, timeout.count()) > 0; }

 private:
  Entity ws_;
  std::vector<Entity> conditions_;
};

// Samples a reader rejected for its resource limits since it was created.
std::uint64_t rejected_samples(dds_entity_t reader);

// Copies a std::string into a bounded IDL string (char[N+1]), truncating.
template <std::size_t N>
void set_string(char (&dst)[N], const std::string& src) {
  const std::size_t n = std::min(src.size(), N - 1);
  src.copy(dst, n);
  dst[n] = '\0';
}

}  // namespace pivot::dds
