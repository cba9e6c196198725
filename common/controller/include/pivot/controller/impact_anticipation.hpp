#pragma once
// The answer to an impact before it happens. A real-time plant that reaches an impact before the
// answer to the impact's own sample has arrived has nothing for the new stance (the joints swapped
// roles); it would damp. A controller that sees its swing foot about to touch the ground can
// answer that sample in advance: the post-impact state predicted by the impact map ([PA eq. 4])
// and relabeling, then the answer a step's first tick gives to it (MpcStage::first_tick: plan,
// outputs [PA eq. 19], QP [PA eq. 32], torque law [PA eq. 31]). The plant applies it only at
// that impact and only until the real answer comes (pivot/plant/command_arbiter.hpp).
//
// Behaviour, case by case (tests/controller/impact_anticipation_test.cpp):
//   * time_to_impact(): the swing foot descending (z' < 0) reaches z = 0 (flat ground, the stance
//     frame's) within horizon_s at its current velocity -> the seconds until then; rising, or
//     farther than the horizon, or horizon_s = 0 -> nothing.
//   * answer() foresees an impact only once the swing foot has risen above lift_height in the
//     step (step_index): as the plant counts an impact, so the trailing foot leaving the ground
//     at a step's start is none.
//   * answer(): with an impact within the horizon, the state at the impact is the current one
//     moved on at its velocity for that time; the impact map gives the state after it, in the
//     frame at the new stance foot; the torque is the first tick's answer to that state, in
//     physical joint order for the new stance. Nothing without an impact within the horizon.
//   * answer() changes no state of another controller: it has its own MPC stage.
#include <optional>

#include "pivot/controller/walking_controller.hpp"
#include "pivot/model/joint_map.hpp"

namespace pivot {

class ImpactAnticipation {
 public:
  ImpactAnticipation(const BipedModel& model, const ControllerConfig& config, double horizon_s, double lift_height = 0.005);

  std::optional<double> time_to_impact(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;

  struct Answer {
    JointVector torque;       // physical joints, for the new stance
    Leg stance = Leg::Right;  // the new stance
    CanonicalState state;     // the predicted post-impact state, in the new stance frame
    double in_s = 0;          // the impact predicted this far ahead
  };
  // `gait`: the parameters in force (the newest reference's).
  std::optional<Answer> answer(Leg stance, unsigned step_index, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               const GaitParameters& gait);

  double horizon_s() const { return horizon_s_; }

 private:
  const BipedModel& model_;
  MpcStage stage_;
  double horizon_s_, lift_height_;
  bool started_ = false, lifted_ = false;  // the swing foot above lift_height in step step_
  unsigned step_ = 0;
};

}  // namespace pivot
