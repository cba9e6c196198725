#pragma once
// The five-link biped built from ODE rigid bodies and joints (issue 2). The stance foot is held
// by a universal joint to the world at the foot point whose axes are the stance frame's x axis
// and the tibia's y axis: no slip, no rotation about the vertical, exactly the paper's q1, q2.
// When the swing foot reaches the ground moving down after it has lifted, the pivot joint moves
// to it and ODE's constraint solver applies the perfectly inelastic impact impulse.
#include <memory>
#include <string>

#include "pivot/plant/plant.hpp"

namespace pivot {

class OdePlant : public Plant {
 public:
  OdePlant(const BipedModel& model, const PlantConfig& config);
  ~OdePlant() override;

  void reset(const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override;
  using Plant::step;
  StepEvents step(const JointVector& physical_torque, double dt) override;
  RobotBodies bodies() const override;
  const char* engine() const override { return "ode"; }
  bool prepare_thread() override;  // dAllocateODEDataForThread

 private:
  struct Impl;
  void attach_pivot(Leg leg);
  void apply_torques();
  void world_step(double dt);
  void restore(const RobotBodies& b);
  void do_impact(const RobotBodies& b, StepEvents& ev);

  std::unique_ptr<Impl> impl_;
};

}  // namespace pivot
