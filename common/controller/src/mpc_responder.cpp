#include "pivot/controller/mpc_responder.hpp"

#include "pivot/model/joint_map.hpp"

namespace pivot {

MpcResponder::MpcResponder(const BipedModel& model, const ControllerConfig& controller, MpcResponderConfig config)
    : model_(model), config_(std::move(config)), mpc_(model, controller), anticipation_(model, controller, config_.impact_anticipation_s) {}

JointCommandSample MpcResponder::command(std::uint64_t sensor_seq, std::int64_t now_ns) {
  JointCommandSample c;
  c.seq = next_seq_++;
  c.sensor_seq = sensor_seq;
  c.stamp_ns = now_ns;
  c.sender = config_.sender;
  return c;
}

MpcResponse::Change MpcResponder::set_degraded(bool degraded) {
  const bool was = degraded_;
  degraded_ = degraded;
  if (degraded && !was) return MpcResponse::Change::Degraded;
  if (!degraded && was) return MpcResponse::Change::Recovered;
  return MpcResponse::Change::None;
}

MpcResponse MpcResponder::answered(MpcResponse r) {
  answers_.remember(r.command.sensor_seq, r.command);
  return r;
}

const JointCommandSample* MpcResponder::repeat_of(std::uint64_t sensor_seq) {
  if (answers_.classify(sensor_seq) != AnswerCache<JointCommandSample>::Kind::Repeat) return nullptr;
  answers_.count_repeat();
  return &answers_.last();
}

std::string MpcResponder::summary() const {
  return std::to_string(damping_answers_) + " damping, " + std::to_string(local_starts_) +
         " answered before their step's reference came (the step start their own), " + std::to_string(anticipated_) +
         " carrying an anticipated impact answer, " + std::to_string(answers_.repeats()) + " re-published samples answered again";
}

MpcResponse MpcResponder::damping(std::uint64_t sensor_seq, Leg, const std::string& why, std::int64_t now_ns) {
  MpcResponse r;
  r.command = command(sensor_seq, now_ns);
  r.command.mode = CommandMode::Damping;
  r.command.damping_gain = config_.damping_gain;
  r.damping_reason = why;
  r.change = set_degraded(true);
  ++damping_answers_;
  return answered(std::move(r));
}

MpcResponse MpcResponder::respond(const RobotStateSample& s, const std::optional<GaitReferenceSample>& reference,
                                  std::uint64_t reference_seq, bool own_step, const std::optional<std::string>& reference_problem,
                                  std::int64_t now_ns) {
  if (!reference)
    return damping(s.sensor_seq, s.stance, "no GaitReference for sensor sample " + std::to_string(reference_seq) + " within the timeout",
                   now_ns);
  const bool other_step = own_step && (reference->step_index != s.step_index || reference->stance != s.stance);
  if (reference_problem || other_step) {
    MpcResponse r = damping(
        s.sensor_seq, s.stance,
        "GaitReference " + std::to_string(reference_seq) + (reference_problem ? ": " + *reference_problem : " is for another step/stance"),
        now_ns);
    r.input_rejected = true;
    return r;
  }
  GaitReferenceSample ref = *reference;
  if (config_.pairing == ReferencePairing::StepStart) {
    if (!own_step) {
      if (!local_start_ || local_start_->first != s.step_index)
        local_start_.emplace(s.step_index, WalkingController::step_start_of(model_, s.stamp_ns * 1e-9, s.q));
      ref.start = local_start_->second;
      ++local_starts_;
    }
    ref.plan = plan_of_sample(model_, ref.params, ref.start, s.stamp_ns * 1e-9, s.q, s.qd);
  }
  MpcResponse r;
  r.control = mpc_.update(s.stamp_ns * 1e-9, s.step_index, s.q, s.qd, ref.plan, StepStart{}, ref.start.t_start);
  r.command = command(s.sensor_seq, now_ns);
  r.command.mode = CommandMode::Torque;
  r.command.torque = physical_from_actuated(r.control->u, s.stance);
  if (const auto a = anticipation_.answer(s.stance, s.step_index, s.q, s.qd, ref.params)) {
    r.command.impact_torque = a->torque;
    ++anticipated_;
  }
  r.change = set_degraded(false);
  return answered(std::move(r));
}

}  // namespace pivot
