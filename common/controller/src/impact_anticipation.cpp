#include "pivot/controller/impact_anticipation.hpp"

#include <stdexcept>

#include "pivot/model/impact_map.hpp"

namespace pivot {

namespace {
ControllerConfig synchronous(ControllerConfig c) {
  c.async_qp = false;  // first_tick solves at once; no worker thread for a stage that never ticks
  return c;
}
}  // namespace

ImpactAnticipation::ImpactAnticipation(const BipedModel& model, const ControllerConfig& config, double horizon_s, double lift_height)
    : model_(model), stage_(model, synchronous(config)), horizon_s_(horizon_s), lift_height_(lift_height) {
  if (!(horizon_s >= 0 && horizon_s <= 0.02)) throw std::invalid_argument("impact anticipation horizon must be in [0, 0.02] s");
}

std::optional<double> ImpactAnticipation::time_to_impact(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  if (horizon_s_ <= 0) return std::nullopt;
  const double z = model_.swing_foot<double>(q).z();
  const double zd = model_.swing_foot_velocity<double>(q, qd).z();
  if (!(zd < 0)) return std::nullopt;
  const double t = std::max(0.0, z / -zd);
  if (t > horizon_s_) return std::nullopt;
  return t;
}

std::optional<ImpactAnticipation::Answer> ImpactAnticipation::answer(Leg stance, unsigned step_index, const Eigen::VectorXd& q,
                                                                     const Eigen::VectorXd& qd, const GaitParameters& gait) {
  if (!started_ || step_index != step_) started_ = true, step_ = step_index, lifted_ = false;
  lifted_ = lifted_ || model_.swing_foot<double>(q).z() > lift_height_;
  if (!lifted_) return std::nullopt;
  const auto t = time_to_impact(q, qd);
  if (!t) return std::nullopt;
  StanceFrame frame;
  frame.stance = stance;
  const Eigen::VectorXd q_minus = q + *t * qd;  // [PA eq. 4] at the predicted instant the foot reaches the ground
  const ImpactResult r = impact(model_, frame, q_minus, qd);
  const StepStart start = WalkingController::step_start_of(model_, 0, r.q);  // the first sample of the step: time 0 on its clock
  const ControlStep c = stage_.first_tick(r.q, r.qd, plan_of_sample(model_, gait, start, 0, r.q, r.qd), start);
  Answer a;
  a.stance = r.frame.stance;
  a.torque = physical_from_actuated(c.u, a.stance);
  a.state.q = r.q;
  a.state.qd = r.qd;
  a.in_s = *t;
  return a;
}

}  // namespace pivot
