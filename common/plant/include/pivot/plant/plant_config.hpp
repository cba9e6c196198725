#pragma once
// Settings of the simulated plant (deploy/config/plant.yaml).
#include <cstdint>

#include "pivot/terrain/terrain.hpp"

namespace pivot {

// Sensor imperfections; all zero (off) by default.
struct SensorNoise {
  double encoder_resolution = 0;    // quantisation step of joint angles [rad]; 0: exact
  double encoder_velocity_std = 0;  // white noise on joint velocities [rad/s]
  double gyro_std = 0;              // white noise [rad/s]
  double gyro_bias = 0;             // constant bias on every axis [rad/s]
  double accel_std = 0;             // white noise [m/s^2]
  double accel_bias = 0;            // constant bias on every axis [m/s^2]
  double torque_std = 0;            // white noise on measured torques [N m]
  // The IMU's orientation (an AHRS's estimate): white noise, a random rotation of this standard
  // deviation about each torso axis per sample, and a constant tilt about the torso's x and y
  // axes (a misaligned mount, an uncorrected AHRS drift) [rad]
  double orientation_std = 0;
  double orientation_bias = 0;
  std::uint64_t seed = 1;
  bool enabled() const {
    return encoder_resolution > 0 || encoder_velocity_std > 0 || gyro_std > 0 || gyro_bias != 0 || accel_std > 0 || accel_bias != 0 ||
           torque_std > 0 || orientation_std > 0 || orientation_bias != 0;
  }
};

// How the feet meet the ground. Pinned: the stance foot is held by a universal joint at the
// foot point (the paper's pivot: no slip, no lift-off, no rotation about the vertical, any
// force). Frictional: each foot is a small sphere in unilateral Coulomb contact with the ground
// (ODE contact joints), with torsional friction from a contact patch; lift-off, slip, the
// rotation about the vertical and the swing foot's impact come from the physics.
enum class ContactModel { Pinned, Frictional };
// The frictional ODE plant holds each foot's |F_t| <= mu F_n (1 + kCoulombTolerance)
// (OdePlant::resolve_coulomb): a sliding foot is on the cone, to this relative tolerance.
constexpr double kCoulombTolerance = 1e-4;
const char* contact_model_name(ContactModel c);

struct PlantConfig {
  ContactModel contact = ContactModel::Pinned;
  double physics_rate_hz = 1000;      // fixed physics step; sensors at the same rate
  double impact_substep_s = 1e-5;     // ODE step that resolves the inelastic impact impulse
  double friction_coefficient = 0.7;  // Coulomb mu; pinned: the reported ratio |F_t|/F_n is checked against it
  // Frictional contact.
  double foot_radius = 0.02;       // the foot sphere, centred on the foot point [m]
  double patch_radius = 0.1;       // contact patch: torsional friction mu (2/3) patch_radius F_n [m]
  double contact_stiffness = 1e6;  // ground spring [N/m] (ODE soft ERP/CFM at the physics step)
  double contact_damping = 2e4;    // ground damper [N s/m]
  double touchdown_force = 30;     // the swing foot, having lifted, becomes the stance foot above this normal force [N]
  double lift_height = 0.005;      // swing foot must rise above this before an impact counts [m]
  double scuff_depth = 0.01;       // a foot deeper than this below ground (not an impact) is a fall [m]
  double min_torso_height = 0.45;  // torso COM below this is a fall [m]
  bool exact_impact_time = true;   // re-step the tick so the impact happens when the foot reaches z = 0
  double erp = 0.2;                // ODE error reduction parameter
  double cfm = 1e-10;              // ODE constraint force mixing
  SensorNoise noise;
  Terrain terrain;  // the ground (terrain.yaml); anything but flat needs frictional contact
  double dt() const { return 1.0 / physics_rate_hz; }
  // Throws std::invalid_argument naming the field if a value is out of range.
  void validate() const;
};

}  // namespace pivot
