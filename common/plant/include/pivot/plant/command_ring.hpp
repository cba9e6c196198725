#pragma once
// The plant's second intake (docs/operations.md "A receive path per core"): JointCommand
// samples a relay process (pivot_command_relay, on the backup tick's core) received, handed to
// the plant through shared memory. DDS gives each process one set of receive threads per
// domain, so a plant whose receive thread sits on a stalled core takes no answer of any lane;
// the relay's own receive threads run on the other core, and the plant's tick (or its backup)
// takes what the relay wrote without waiting on any thread of the stalled core.
//
// Behaviour (tests/plant/command_ring_test.cpp):
//   * One producer (the relay, which serializes its own writers) and one consumer at a time
//     (the plant, under its input lock); lock-free: neither side ever waits for the other.
//   * Bounded: `capacity` records; a push into a full ring drops that record and counts it
//     (the consumer takes every tick, so a full ring means the plant is not taking).
//   * A record is plain data of fixed size; what the consumer reads back is checked as bytes
//     from outside: the sender name is cut at its bound, a mode outside the enum is Unknown
//     (the arbiter refuses it), a header that is not this layout's is refused at attach.
//   * The producer stamps a heartbeat (its clock, ns) so the plant can tell a live relay.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "pivot/model/joint_command.hpp"

namespace pivot {

// One JointCommandSample as plain data.
struct CommandRecord {
  static constexpr std::size_t kSenderBytes = 48;
  std::uint64_t seq, sensor_seq, writer;
  std::int64_t stamp_ns, received_ns;
  std::int32_t mode, raw_mode, writer_rank, has_impact;
  double torque[kNumActuated], impact_torque[kNumActuated], damping_gain;
  char sender[kSenderBytes];
};
CommandRecord to_record(const JointCommandSample& c);
JointCommandSample from_record(const CommandRecord& r);

class CommandRing {
 public:
  struct Header {
    std::uint64_t magic, capacity, record_bytes;
    std::atomic<std::uint64_t> head;  // records pushed (the producer's)
    std::atomic<std::uint64_t> tail;  // records taken (the consumer's)
    std::atomic<std::uint64_t> dropped;
    std::atomic<std::int64_t> heartbeat_ns;
  };
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the ring needs lock-free 64-bit atomics in shared memory");
  static constexpr std::uint64_t kMagic = 0x50495654524e4731ull;  // "PIVTRNG1"
  static constexpr std::uint64_t kMaxCapacity = 1u << 16;

  // A new ring in an anonymous shared-memory file (memfd); fd() is passed to the relay.
  static CommandRing create(std::uint64_t capacity);
  // The ring in shared-memory file `fd` (the relay's side); throws if it is not a ring.
  static CommandRing attach(int fd);
  CommandRing(CommandRing&& o) noexcept;
  CommandRing& operator=(CommandRing&&) = delete;
  CommandRing(const CommandRing&) = delete;
  ~CommandRing();

  bool push(const JointCommandSample& c);  // false: full, the record dropped (counted)
  std::optional<JointCommandSample> pop();
  void beat(std::int64_t now_ns) { header_->heartbeat_ns.store(now_ns, std::memory_order_release); }
  std::int64_t heartbeat_ns() const { return header_->heartbeat_ns.load(std::memory_order_acquire); }
  std::uint64_t pushed() const { return header_->head.load(std::memory_order_acquire); }
  std::uint64_t dropped() const { return header_->dropped.load(std::memory_order_acquire); }
  std::uint64_t capacity() const { return capacity_; }
  // Tests and fuzzing: the counters as a producer that broke the protocol might leave them.
  void set_counters(std::uint64_t head, std::uint64_t tail) { header_->head.store(head), header_->tail.store(tail); }
  int fd() const { return fd_; }

 private:
  CommandRing(int fd, void* map, std::size_t bytes, std::uint64_t capacity);
  static std::size_t bytes_for(std::uint64_t capacity);
  CommandRecord* records() const;

  int fd_;
  void* map_;
  std::size_t bytes_;
  std::uint64_t capacity_;
  Header* header_;
};

}  // namespace pivot
