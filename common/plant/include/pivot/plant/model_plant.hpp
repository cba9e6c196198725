#pragma once
// The paper's hybrid model as a plant (issue 5): the stance dynamics M qdd + h = B u of the
// common model integrated with fixed-step RK4, and the analytic impact map Delta ([PA eq. 4]) with
// relabeling at the instant the swing foot reaches the ground. Same interface and sensors as
// OdePlant, so the stack runs on either unchanged.
#include "pivot/plant/plant.hpp"

namespace pivot {

class ModelPlant : public Plant {
 public:
  ModelPlant(const BipedModel& model, const PlantConfig& config);
  void reset(const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override;
  using Plant::step;
  StepEvents step(const JointVector& physical_torque, double dt) override;
  RobotBodies bodies() const override { return bodies_from_state(model_, frame_, q_, qd_); }
  const char* engine() const override { return "model"; }

 private:
  Eigen::VectorXd acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointVector& u) const;
  void integrate(double h, const JointVector& u);  // RK4 in sub-steps of at most 0.5 ms

  Eigen::VectorXd q_ = Eigen::VectorXd::Zero(kNumQ);
  Eigen::VectorXd qd_ = Eigen::VectorXd::Zero(kNumQ);
};

}  // namespace pivot
