#pragma once
// The five-link biped built from ODE rigid bodies and joints (issue 2).
// contact: pinned. The stance foot is held by a universal joint to the world at the foot point
// whose axes are the stance frame's x axis and the tibia's y axis: no slip, no rotation about
// the vertical, exactly the paper's q1, q2. When the swing foot reaches the ground moving down
// after it has lifted, the pivot joint moves to it and ODE's constraint solver applies the
// perfectly inelastic impact impulse.
// contact: frictional. Each foot is a sphere centred on the foot point, in unilateral contact
// with the ground plane (ODE contact joints: Coulomb friction mu, the pyramid re-solved onto the
// cone and against a sliding foot's slip by resolve_coulomb, torsional friction of a contact
// patch, a spring-damper ground). The stance frame follows the stance foot each
// step (its point and its tibia's heading); the swing foot, having lifted, loaded above
// touchdown_force is the impact (the physics resolves its impulse within the step).
#include <cstdint>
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
  // Steps whose first solve left the friction cone and were solved again with the friction
  // bounded in force (resolve_coulomb), and those whose normal force had not settled after it.
  CoulombCounts coulomb_counts() const override { return {coulomb_resolves_, coulomb_unresolved_}; }

 private:
  struct Impl;
  void attach_pivot(Leg leg);
  void apply_torques();
  struct FrictionBound {
    Eigen::Vector3d dir = Eigen::Vector3d::UnitX();  // the first friction direction
    double t1 = 0, t2 = 0, spin = 0;                 // force bounds [N], [N], [N m]
    bool pyramid = false;                            // ODE's pyramid (mu F_n per tangent) instead
  };
  void solve_step(double dt);  // torques applied, one dWorldStep
  void world_step(double dt);
  void make_foot_contacts(double dt, const FrictionBound* bound);
  void resolve_coulomb(double dt, const RobotBodies& before, StepEvents& ev);
  Eigen::Vector3d contact_point_velocity(const RobotBodies& b, int leg, const Eigen::Vector3d& n) const;
  void restore(const RobotBodies& b);
  void do_impact(const RobotBodies& b, StepEvents& ev);
  StepEvents frictional_step(double dt, StepEvents& ev);
  void update_contacts(const StepEvents& ev);

  std::unique_ptr<Impl> impl_;
  std::uint64_t coulomb_resolves_ = 0, coulomb_unresolved_ = 0;
};

}  // namespace pivot
