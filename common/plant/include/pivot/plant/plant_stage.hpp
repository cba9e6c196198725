#pragma once
// The plant stage without its transport: a Plant driven by JointCommands through the
// CommandArbiter and controlled by SimControl, in real time or lockstep. The plant service
// (services/plant) only moves messages in and out of it. Pure: no DDS, time passed in.
//
// Behaviour, case by case (tests/plant/plant_stage_test.cpp):
//   * sample() is what the service publishes: sensor readings and ground truth with seq().
//     seq() advances by one at every tick, held or stepped.
//   * Real time: offer() hands each command to the arbiter; tick() steps the plant with the
//     arbiter's torque, or, before the first command, holds the state (a new seq, no step).
//     awaiting_stance_answer(): the tick after an impact has no answer for the new stance yet
//     (the service waits up to stance_grace_s for one before it ticks; then an anticipated
//     impact answer, else damping: command_arbiter.hpp). Each tick driven by an anticipation
//     is logged at its impact's first, with the anticipation error when the answer comes.
//   * Lockstep: answer() steps the plant once with the command answering the current sample
//     (true: publish the next one); an answer to an older sample is skipped; one to a future
//     sample refused; an invalid answer steps with damping. unanswered() at a resend steps with
//     a standby's answer to the sample when the owner's is missing (a lockstep takeover), else
//     notes the resend.
//   * A switch of command source (the arbiter's, real time or lockstep) is logged with its cause,
//     the gap and the torque jump, and becomes the status error.
//   * An impact makes the next sample the new stance's first (the arbiter's stance guard).
//   * A fall is reported once (error and log), until a reset.
//   * SimControl: at most max_per_tick per cycle (begin_cycle()); the rest of the queue is
//     refused as a flood. A reset forgets the commands (hold until the next one) and starts a
//     stance at a new sample, so commands computed before it only damp; control() returns
//     true: publish that sample.
//   * Commands inside the tick: a tick stepped with a command older than the answer to the
//     previous sample is a late command tick (counted). Each accepted command of the owner
//     that carries its reception time (received_ns) and answers a newer sample than the last
//     one noted is a receipt; sample() hands the receipts since the previous sample out with
//     it (at most GroundTruthSample::kMaxCommandReceipts; the rest counted as dropped).
//   * E-stop (estop()): latched, every tick after it damps (u = -k qd) whatever command
//     arrives, in real time and lockstep, until a release; the damped ticks are counted
//     (estop_ticks), the engage is the status error and logged. A reset does not release it.
//   * Every refusal is counted, becomes the status error and is logged, once per cause per
//     second (the suppressed ones are counted in the next line).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pivot/log_throttle.hpp"
#include "pivot/plant/command_arbiter.hpp"
#include "pivot/plant/estop_latch.hpp"
#include "pivot/plant/ground_truth.hpp"
#include "pivot/plant/intake_duplicates.hpp"
#include "pivot/plant/plant_service_config.hpp"
#include "pivot/plant/sim_control.hpp"

namespace pivot {

struct PlantSample {
  SensorSample sensors;
  GroundTruthSample truth;  // truth.seq is the sensor sample's sequence number
};

struct PlantStageCounters {
  std::uint64_t steps = 0;
  std::uint64_t rejected = 0;   // commands, SimControl and SimControl floods
  std::uint64_t fallbacks = 0;  // watchdog and stance-switch ticks
  std::uint64_t source_switches = 0;
  std::uint64_t flooded = 0;              // SimControl beyond max_per_tick
  std::uint64_t unanswered = 0;           // lockstep resends
  std::uint64_t late_commands = 0;        // ticks stepped before the answer to the previous sample arrived
  std::uint64_t estop_ticks = 0;          // ticks damped by the e-stop
  std::uint64_t redundancy_losses = 0;    // times no standby was ready to take over any more
  std::uint64_t unprotected_ticks = 0;    // ticks without a ready standby, after one had been
  std::uint64_t stance_bridge_ticks = 0;  // impact ticks a standby's answer drove instead of damping
  std::uint64_t anticipated_ticks = 0;    // impact ticks an anticipated impact answer drove instead of damping
  std::uint64_t anticipated_impacts = 0;
  double max_anticipation_error = 0;  // [N m]
};

class PlantStage {
 public:
  using ErrorSink = std::function<void(const std::string&)>;  // the service's status error

  PlantStage(const PlantServiceConfig& config, const BipedModel& model, InitialStates states, ErrorSink error);

  // Real time.
  // `via`: the intake it came through; the second copy of a command is dropped (counted).
  void offer(const JointCommandSample& c, double now, Intake via = Intake::Own);
  void tick(double now);
  const IntakeDuplicates& intake_duplicates() const { return duplicates_; }
  // Real time: this tick starts a new stance and no answer to its first sample is here yet.
  bool awaiting_stance_answer() const { return arbiter_.awaiting_stance_answer(seq_, stance_first_seq_); }
  // Lockstep.
  // `via` as offer()'s (a plant switched to lockstep at run time keeps its second intake).
  bool answer(const JointCommandSample& c, double now, Intake via = Intake::Own);
  // The current sample unanswered at a resend: true if a standby's answer stepped the plant
  // (the owner's missing; publish the next sample), else a resend is noted.
  bool unanswered(double now);
  // SimControl.
  void begin_cycle() { controls_this_cycle_ = 0; }
  bool control(const SimControlSample& s, double now);
  // EStop: engage or release the latch.
  void estop(const EStopSample& s, double now);
  bool estopped() const { return estop_.engaged(); }

  // What to publish now; the command receipts since the previous call move into it.
  PlantSample sample();
  std::uint64_t seq() const { return seq_; }
  bool paused() const { return control_.paused(); }
  bool lockstep() const { return lockstep_; }
  bool degraded() const { return plant_->fallen() || arbiter_.in_fallback() || estop_.engaged(); }
  PlantStageCounters counters() const;
  const Plant& plant() const { return *plant_; }
  // The calling thread may step the plant from now on (Plant::prepare_thread).
  bool prepare_thread() { return plant_->prepare_thread(); }
  const std::string& current_state() const { return control_.current_state(); }

 private:
  void step(const JointVector& torque, double now);
  void report(const std::string& kind, const std::string& what, double now);
  void note(const CommandVerdict& v, const JointCommandSample& c, double now);
  void note_switch(const TickDecision& d);
  void receipt(const JointCommandSample& c);
  JointVector joint_velocity() const;

  PlantServiceConfig config_;
  std::unique_ptr<Plant> plant_;
  CommandArbiter arbiter_;
  IntakeDuplicates duplicates_;
  SimControlHandler control_;
  EStopLatch estop_;
  std::string first_owner_;       // logged once
  double unprotected_since_ = 0;  // when the last loss of redundancy began
  std::uint64_t estop_ticks_ = 0;
  ErrorSink error_;
  log::Throttle throttle_;
  bool lockstep_;
  bool fall_reported_ = false;
  int controls_this_cycle_ = 0;
  std::uint64_t seq_ = 0, stance_first_seq_ = 0, steps_ = 0, flooded_ = 0, unanswered_ = 0;
  std::uint64_t coulomb_unresolved_seen_ = 0;  // Plant::coulomb_counts().unresolved already reported
  std::vector<CommandReceipt> receipts_;       // since the previous sample
  std::uint64_t receipts_dropped_ = 0, late_ticks_ = 0, last_receipt_seq_ = 0;
  bool any_receipt_ = false;
};

}  // namespace pivot
