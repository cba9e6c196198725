#pragma once
// Which of the JointCommand writers drives the plant. DDS EXCLUSIVE ownership would hand the
// topic to whichever writer declares the highest strength, a number any writer may choose; so
// the plant reads JointCommand SHARED and decides itself, with the same rule inside a range it
// trusts. Pure: writers are opaque ids (DDS publication handles), time passed in.
//
// Behaviour, case by case (tests/command_arbiter_test.cpp, WriterOwnership.*):
//   * A writer whose ownership strength lies outside [min_strength, max_strength] is out of
//     range: never an owner, never counted as live.
//   * A writer is live while its last sample is at most lease_s old (the MPC's liveliness
//     lease: a writer at 1 kHz that falls silent for lease_s is dead).
//   * The owner is the live writer of the highest strength; between equal strengths the
//     current owner keeps the topic, else the lowest id (deterministic, and the plant reports
//     the tie as a conflict).
//   * Samples of live writers that are not the owner are standby samples (a hot standby).
#include <cstdint>
#include <map>
#include <optional>

namespace pivot {

struct OwnershipConfig {
  std::int32_t min_strength = 0;
  std::int32_t max_strength = 100;
  double lease_s = 0.02;
  void validate() const;
};

class WriterOwnership {
 public:
  enum class Role { Owner, Standby, OutOfRange };
  explicit WriterOwnership(const OwnershipConfig& config);

  // A sample of `writer` with `strength` arrived at `now`: the writer's role for it.
  Role offer(std::uint64_t writer, std::int32_t strength, double now);
  std::optional<std::uint64_t> owner(double now) const;
  int live_writers(double now) const;
  const OwnershipConfig& config() const { return config_; }

 private:
  struct Seen {
    std::int32_t strength;
    double last;
  };
  bool live(const Seen& s, double now) const { return now - s.last <= config_.lease_s; }
  OwnershipConfig config_;
  std::map<std::uint64_t, Seen> writers_;
  std::optional<std::uint64_t> owner_;
};

}  // namespace pivot
