#pragma once
// What the MPC answers a sensor sample with: the MPC service's decisions, without DDS, so each
// case is a unit test (tests/controller/mpc_responder_test.cpp). The service only reads, pairs
// (StateReferenceJoin), converts, calls this and writes.
//
// Cases, for a RobotState `s` paired with its GaitReference:
//   - no reference within the timeout          -> damping, "no GaitReference ... within the timeout";
//   - a reference with a problem (non-finite,
//     out of bounds: the converter's verdict)   -> damping, the input counted as rejected;
//   - the reference of s's own step, but for
//     another step or stance                    -> damping, rejected;
//   - otherwise                                 -> torque: outputs [PA eq. 19] with the reference's
//     (frozen) coefficients, the QP [PA eq. 32] [PA eq. 33], feedback linearization [PA eq. 31],
//     and the anticipated answer to the next impact when one is predicted within the horizon.
//   With StepStart pairing the plan is that of s itself from its step's start: the reference's
//   start for its own step; before the planner's reference of a new step is here, the start
//   from that step's first state (the planner's own function) with the newest parameters.
// A bad input (damping) makes the responder degraded; the next torque answer ends it. Each
// answer says whether it changed that state, for the log. A sample answered before and
// re-published (lockstep: its command was lost) gets that same answer again (repeat_of).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "pivot/controller/gait_reference.hpp"
#include "pivot/controller/impact_anticipation.hpp"
#include "pivot/controller/state_reference_join.hpp"
#include "pivot/controller/walking_controller.hpp"
#include "pivot/model/joint_command.hpp"
#include "pivot/model/robot_state.hpp"
#include "pivot/stream/answer_cache.hpp"

namespace pivot {

struct MpcResponderConfig {
  std::string sender;  // JointCommand.sender
  double damping_gain = 0;
  ReferencePairing pairing = ReferencePairing::SameSample;
  double impact_anticipation_s = 0;  // 0: no anticipated impact answer
};

struct MpcResponse {
  JointCommandSample command;
  std::optional<ControlStep> control;  // a torque answer's controller step (its QP: MpcDiagnostics)
  std::string damping_reason;          // a damping answer's reason (empty for torque)
  bool input_rejected = false;         // the reference was refused (counted)
  enum class Change { None, Degraded, Recovered } change = Change::None;
};

class MpcResponder {
 public:
  MpcResponder(const BipedModel& model, const ControllerConfig& controller, MpcResponderConfig config);

  // The damping answer to sensor sample `sensor_seq` (an input missing, stale or bad: `why`).
  MpcResponse damping(std::uint64_t sensor_seq, Leg stance, const std::string& why, std::int64_t now_ns);
  // The answer to `s` paired with `reference` (nullopt: none within the timeout). `own_step`:
  // the reference is of s's own step (StateReferenceJoin's pair); `reference_problem`: the
  // converter's verdict on the received reference.
  MpcResponse respond(const RobotStateSample& s, const std::optional<GaitReferenceSample>& reference, std::uint64_t reference_seq,
                      bool own_step, const std::optional<std::string>& reference_problem, std::int64_t now_ns);

  // The answer already given to `sensor_seq` if it is the newest answered sample again (counted),
  // else null.
  const JointCommandSample* repeat_of(std::uint64_t sensor_seq);

  // For the service's last log line: damping answers, step starts of their own, anticipated
  // impact answers, re-published samples answered again.
  std::string summary() const;

  bool degraded() const { return degraded_; }
  std::uint64_t damping_answers() const { return damping_answers_; }
  std::uint64_t local_starts() const { return local_starts_; }  // answered from their own step start
  std::uint64_t anticipated() const { return anticipated_; }    // torque answers carrying an impact answer
  std::uint64_t repeats() const { return answers_.repeats(); }

 private:
  JointCommandSample command(std::uint64_t sensor_seq, std::int64_t now_ns);
  MpcResponse::Change set_degraded(bool degraded);
  MpcResponse answered(MpcResponse r);  // remembered for a repeat

  const BipedModel& model_;
  MpcResponderConfig config_;
  MpcStage mpc_;
  ImpactAnticipation anticipation_;
  std::optional<std::pair<std::uint32_t, StepStart>> local_start_;  // a step's start from its first state
  AnswerCache<JointCommandSample> answers_;
  std::uint64_t next_seq_ = 0, damping_answers_ = 0, local_starts_ = 0, anticipated_ = 0;
  bool degraded_ = false;
};

}  // namespace pivot
