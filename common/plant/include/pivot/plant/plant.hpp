#pragma once
// A simulated plant: the robot on the ground (a pinned stance foot, or feet in frictional
// contact: plant_config.hpp), impacts and falls.
// What every plant shares (torque clamping, sensors with noise, fall detection, the impact
// record) lives here; OdePlant (ODE) and ModelPlant (the paper's hybrid model, RK4 and the
// analytic impact map) implement the physics.
#include <array>
#include <memory>
#include <random>
#include <string>

#include "pivot/model/joint_map.hpp"
#include "pivot/model/sensor_sample.hpp"
#include "pivot/plant/plant_config.hpp"

namespace pivot {

// One foot on the ground, as the plant's physics has it.
struct FootContact {
  bool contact = false;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     // ground reaction on the foot, world [N]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // of the foot point, world [m/s]; in contact, of the point on the
                                                       // ground (a sphere's lowest point): its horizontal part is the slip
  double yaw_moment = 0;                               // the ground's moment on the foot about the vertical through the foot point [N m]
                                                       // (pinned: what the pin holds; frictional: the patch's torsional friction)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // the ground's unit normal at the contact, world (terrain.yaml's slopes)
  double normal_force() const { return force.dot(normal); }
  double tangential_force() const { return (force - normal_force() * normal).norm(); }
};

struct StepEvents {
  bool impact = false;   // an impact (stance switch) happened during this step
  bool fell = false;     // the robot fell during this step
  bool clamped = false;  // some commanded torque exceeded the limit and was clamped
};

class Plant {
 public:
  Plant(const BipedModel& model, const PlantConfig& config);
  virtual ~Plant() = default;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Place the robot at (q, qd) in `frame`; clears fall, step counter and time.
  virtual void reset(const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) = 0;
  // Apply physical joint torques (clamped to the model's limit) for one physics step.
  StepEvents step(const JointVector& physical_torque) { return step(physical_torque, config_.dt()); }
  // Advance by an arbitrary dt (tests use small steps for finite differences).
  virtual StepEvents step(const JointVector& physical_torque, double dt) = 0;
  // External force at a body's COM (world frame) for `duration` seconds.
  void push(int physical_link, const Eigen::Vector3d& force, double duration);
  virtual RobotBodies bodies() const = 0;
  virtual const char* engine() const = 0;
  // Makes the calling thread fit to step this plant (a second thread that serves ticks:
  // pivot/plant/backed_up_tick_schedule.hpp); false if the engine refused.
  virtual bool prepare_thread() { return true; }

  const BipedModel& model() const { return model_; }
  const PlantConfig& config() const { return config_; }
  const StanceFrame& frame() const { return frame_; }
  CanonicalState state() const { return state_from_bodies(frame_, bodies()); }  // the paper's q, qd
  SensorSample sensors();                                                       // current sensor readings (noise per config)
  double time() const { return time_; }
  unsigned step_index() const { return step_index_; }
  bool fallen() const { return !fall_reason_.empty(); }
  const std::string& fall_reason() const { return fall_reason_; }
  // Ground reaction force on the stance foot during the last step, world frame [N].
  const Eigen::Vector3d& pivot_force() const { return pivot_force_; }
  // Both feet ([0] right, [1] left) during the last step. Pinned: the stance foot in contact
  // with the pivot force, at rest; the swing foot off the ground.
  std::array<FootContact, 2> feet() const;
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
  // Frictional contact (the ODE plant): steps whose contact forces were solved again to hold the
  // Coulomb cone, and those still outside it after the last pass. 0 for a pinned foot.
  struct CoulombCounts {
    std::uint64_t resolved = 0, unresolved = 0;
  };
  virtual CoulombCounts coulomb_counts() const { return {}; }

  // The height of p above the terrain's ground beneath it [m] (p.z() on flat ground).
  double clearance(const Eigen::Vector3d& p) const;

 protected:
  // Clamps to the torque limit into applied_torque_, counting.
  void clamp_torque(const JointVector& physical_torque, StepEvents& ev);
  // The swing foot, having lifted, reaches the ground moving down.
  bool impact_condition(const RobotBodies& b, double* foot_z = nullptr) const;
  // Falls: anything but the feet on the ground, a foot scuffing deep, the torso too low.
  void check_fall(StepEvents& ev);
  void reset_common(const StanceFrame& frame, const RobotBodies& b);
  // The external push's force on each link this step (world), and its time running out.
  Eigen::Vector3d push_force(int link) const;
  void advance_push(double dt);

  BipedModel model_;
  PlantConfig config_;
  StanceFrame frame_;
  double time_ = 0;
  unsigned step_index_ = 0;
  double swing_max_height_ = 0;  // the swing foot point's highest clearance in this step
  std::string fall_reason_;
  Eigen::Vector3d pivot_force_ = Eigen::Vector3d::Zero();
  double pivot_yaw_moment_ = 0;  // pinned: the pin's moment about the vertical (engines that know it)
  Eigen::Vector3d impact_impulse_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torso_accel_ = Eigen::Vector3d::Zero();
  JointVector applied_torque_ = JointVector::Zero();
  std::uint64_t clamped_count_ = 0;
  ImpactRecord last_impact_;
  std::array<FootContact, 2> feet_;  // frictional contact: set by the engine each step
  int push_link_ = -1;
  Eigen::Vector3d push_ = Eigen::Vector3d::Zero();
  double push_remaining_ = 0;
  std::mt19937_64 rng_{1};
};

enum class PlantEngine { Ode, Model };
// The plant of the given engine ("ode" or "model"). The model plant's stance foot is the paper's
// pin: `config.contact` (the ODE plant's) does not apply to it.
std::unique_ptr<Plant> make_plant(PlantEngine engine, const BipedModel& model, const PlantConfig& config);

}  // namespace pivot
