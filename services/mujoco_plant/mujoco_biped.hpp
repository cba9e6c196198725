#pragma once
// The biped in MuJoCo: the MJCF of `deploy/pivot mjcf` (its names are the contract,
// docs/hardware.md "The MuJoCo plant"), stepped at the 1 kHz tick with the motor torques, read
// out as the sensors and the ground truth of the IDL. No Pivot library: the physics, the
// contact and the readings are MuJoCo's.
#include <mujoco/mujoco.h>

#include <array>
#include <string>

#include "GroundTruth.h"
#include "SensorState.h"

namespace pivot::mujoco {

struct FootReading {
  bool contact = false;
  double force[3] = {0, 0, 0};     // ground on the foot, world [N]
  double velocity[3] = {0, 0, 0};  // of the foot point, world [m/s]; in contact, of the foot's point at the contact (the slip)
  double yaw_moment = 0;           // the ground's moment about the normal [N m]
  double point[3] = {0, 0, 0};     // the foot point (sphere centre), world [m]
  double normal[3] = {0, 0, 1};    // the ground's unit normal at the (deepest) contact, world
  double normal_force() const { return force[0] * normal[0] + force[1] * normal[1] + force[2] * normal[2]; }
};

class MujocoBiped {
 public:
  // Loads the MJCF; throws std::runtime_error with MuJoCo's message or the missing name.
  explicit MujocoBiped(const std::string& mjcf_path);
  ~MujocoBiped();
  MujocoBiped(const MujocoBiped&) = delete;
  MujocoBiped& operator=(const MujocoBiped&) = delete;

  // Resets to the keyframe `name`; false if the model has none of that name.
  bool reset(const std::string& name);
  // Scales each joint's velocity by 1 + u, u uniform in [-fraction, fraction] from this seed (a
  // seeded start off the keyframe, for statistics over starts); the torso's linear velocity
  // takes up the change so that the stance foot (0 right, 1 left) moves as before.
  void perturb_joint_velocities(unsigned seed, double fraction, int stance);
  // One tick of `tick_s` with these motor torques (SensorState joint order), in MuJoCo steps.
  // False if MuJoCo found the simulation unstable (it then resets its data: the tick is lost).
  bool step(const std::array<double, 6>& torque, double tick_s);
  // A force at a link's COM (IDL Body order), world [N], until cleared.
  void set_push(int body, const double force[3]);
  void clear_push();

  void sense(pivot_msg_SensorState& s) const;
  // The physical part of GroundTruth: links, COM, feet, the pivot and the momentum about it.
  void truth(pivot_msg_GroundTruth& g, int stance) const;
  std::array<double, 6> joint_velocity() const;
  const FootReading& foot(int leg) const { return feet_[leg]; }
  double time() const { return data_->time; }
  double torso_height() const;  // the torso COM above the ground beneath it [m]
  double timestep() const { return model_->opt.timestep; }

 private:
  void read_feet();
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  bool is_ground(int geom) const;  // a geom named "ground" or "ground_..." (docs/hardware.md)
  int torso_ = -1;
  int links_[5] = {-1, -1, -1, -1, -1};  // torso, right femur, right tibia, left femur, left tibia
  int foot_geom_[2] = {-1, -1};
  int qpos_[6], dof_[6], actuator_[6];
  std::array<FootReading, 2> feet_;
};

}  // namespace pivot::mujoco
