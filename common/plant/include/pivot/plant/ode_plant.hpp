#pragma once
// The five-link biped built from ODE rigid bodies and joints (issue 2). The stance foot is held
// by a universal joint to the world at the foot point whose axes are the stance frame's x axis
// and the tibia's y axis: no slip, no rotation about the vertical, exactly the paper's q1, q2.
// When the swing foot reaches the ground moving down after it has lifted, the pivot joint moves
// to it and ODE's constraint solver applies the perfectly inelastic impact impulse.
#include <memory>
#include <string>

#include "pivot/model/joint_map.hpp"
#include "pivot/model/sensor_sample.hpp"
#include "pivot/plant/plant_config.hpp"

namespace pivot {

struct StepEvents {
  bool impact = false;   // an impact (stance switch) happened during this step
  bool fell = false;     // the robot fell during this step
  bool clamped = false;  // some commanded torque exceeded the limit and was clamped
};

class OdePlant {
 public:
  OdePlant(const BipedModel& model, const PlantConfig& config);
  ~OdePlant();
  OdePlant(const OdePlant&) = delete;
  OdePlant& operator=(const OdePlant&) = delete;

  // Place the robot at (q, qd) in `frame`; clears fall, step counter and time.
  void reset(const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  // Apply physical joint torques (clamped to the model's limit) for one physics step.
  StepEvents step(const JointVector& physical_torque);
  // Advance by an arbitrary dt (tests use small steps for finite differences).
  StepEvents step(const JointVector& physical_torque, double dt);
  // External force at a body's COM (world frame) for `duration` seconds.
  void push(int physical_link, const Eigen::Vector3d& force, double duration);

  const BipedModel& model() const { return model_; }
  const PlantConfig& config() const { return config_; }
  const StanceFrame& frame() const { return frame_; }
  RobotBodies bodies() const;
  CanonicalState state() const;          // the paper's q, qd in the current stance frame
  SensorSample sensors();                // current sensor readings (noise per config)
  double time() const { return time_; }
  unsigned step_index() const { return step_index_; }
  bool fallen() const { return !fall_reason_.empty(); }
  const std::string& fall_reason() const { return fall_reason_; }
  // Ground reaction force on the stance foot during the last step, world frame [N].
  const Eigen::Vector3d& pivot_force() const { return pivot_force_; }
  // Impulse of the last impact, world frame [N s].
  const Eigen::Vector3d& last_impact_impulse() const { return impact_impulse_; }
  const JointVector& applied_torque() const { return applied_torque_; }
  // The last impact: state just before the impulse (old stance frame) and just after (new frame).
  struct ImpactRecord {
    StanceFrame frame_minus, frame_plus;
    CanonicalState minus, plus;
    RobotBodies bodies_minus, bodies_plus;
    double time = 0;
  };
  const ImpactRecord& last_impact() const { return last_impact_; }
  std::uint64_t clamped_count() const { return clamped_count_; }

 private:
  struct Impl;
  void attach_pivot(Leg leg);
  void apply_torques();
  void world_step(double dt);
  void restore(const RobotBodies& b);
  bool impact_condition(const RobotBodies& b, double* foot_z = nullptr) const;
  void do_impact(const RobotBodies& b, StepEvents& ev);
  void check_fall(StepEvents& ev);

  BipedModel model_;
  PlantConfig config_;
  std::unique_ptr<Impl> impl_;
  StanceFrame frame_;
  double time_ = 0;
  unsigned step_index_ = 0;
  double swing_max_height_ = 0;
  std::string fall_reason_;
  Eigen::Vector3d pivot_force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d impact_impulse_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torso_accel_ = Eigen::Vector3d::Zero();
  JointVector applied_torque_ = JointVector::Zero();
  std::uint64_t clamped_count_ = 0;
  ImpactRecord last_impact_;
};

}  // namespace pivot
