#pragma once
// What the MuJoCo plant applies to its motors each tick, from the JointCommands it was offered:
// the driver's rules of docs/hardware.md ("The watchdog and the command modes", "Never send to
// the motors"), written from that document alone. It obeys one writer (the caller offers only
// the commands read in partition `primary`; no standby arbitration, see docs/hardware.md).
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "JointCommand.h"

namespace pivot::mujoco {

using Torques = std::array<double, 6>;

struct GateConfig {
  double torque_limit = 250;      // |u| <= limit: beyond it clamped and counted [N m]
  double reject_factor = 4;       // beyond reject_factor x limit: garbage, rejected
  int timeout_samples = 20;       // a command answering a sample older than this is stale (20 ms at 1 kHz)
  double damping_gain = 10;       // the driver's damping gain [N m s/rad]
  double max_damping_gain = 200;  // a command asking for more is rejected
  int anticipation_samples = 5;   // impact_torque of a command for one of the last 5 samples before the impact ...
  int anticipation_ticks = 10;    // ... drives at most the first 10 ticks of the new stance
};

enum class TickSource { Command, ImpactAnswer, Damping, Zero, EStop };
const char* tick_source_name(TickSource s);

struct TickTorques {
  Torques torque{};
  TickSource source = TickSource::Damping;
  bool fallback = false;  // the watchdog's damping: no usable command
};

struct GateCounters {
  std::uint64_t accepted = 0, rejected = 0, clamped = 0, superseded = 0;
  std::uint64_t fallback_ticks = 0, impact_answer_ticks = 0, estop_ticks = 0;
};

class CommandGate {
 public:
  explicit CommandGate(const GateConfig& config);
  // A command arrived. Rejects (counted, the reason in last_error) NaN/Inf, an unknown mode, a
  // torque beyond reject_factor x limit, a damping gain above the maximum; ignores one older than
  // the newest accepted (counted as superseded).
  bool offer(const pivot_msg_JointCommand& c);
  // The plant found an impact: `first_seq` is the first sample of the new stance.
  void new_stance(std::uint64_t first_seq);
  // Whether the newest command answers a sample of the current stance.
  bool answers_current_stance() const;
  // The torques of the tick after sample `due_seq` was published, given the joint velocities.
  TickTorques decide(std::uint64_t due_seq, const Torques& joint_velocity);
  void set_estop(bool engaged) { estopped_ = engaged; }
  bool estopped() const { return estopped_; }
  // Forget every command (simulation reset); the e-stop stays latched.
  void clear();
  const GateCounters& counters() const { return counters_; }
  const std::string& last_error() const { return last_error_; }
  std::optional<std::uint64_t> newest_answered() const;
  std::string owner() const;

 private:
  Torques damping(const Torques& qd, double gain) const;
  GateConfig config_;
  std::optional<pivot_msg_JointCommand> newest_;
  std::uint64_t stance_first_seq_ = 0;
  bool estopped_ = false;
  GateCounters counters_;
  std::string last_error_;
};

}  // namespace pivot::mujoco
