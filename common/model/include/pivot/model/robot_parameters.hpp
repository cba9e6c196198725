#pragma once
// Physical parameters of the five-link biped (docs/robot.md). Loaded from YAML by pivot_config.
#include <Eigen/Dense>

namespace pivot {

// One rigid link: mass, COM and inertia about the COM in the link's body frame.
struct LinkInertia {
  double mass = 0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

struct RobotParameters {
  // Torso: box (depth x, width y, height z), COM torso_com_height above the hip midpoint.
  double torso_mass = 40.0;
  Eigen::Vector3d torso_box{0.30, 0.20, 0.50};
  double torso_com_height = 0.20;
  double hip_half_width = 0.10;  // hips at +-hip_half_width along the torso's y axis
  // Femur: hip to knee; COM femur_com below the hip. Uniform cylinder of femur_radius.
  double femur_mass = 8.0;
  double femur_length = 0.40;
  double femur_com = 0.15;
  double femur_radius = 0.06;
  // Tibia: knee to point foot; COM tibia_com below the knee.
  double tibia_mass = 5.85;
  double tibia_length = 0.40;
  double tibia_com = 0.18;
  double tibia_radius = 0.05;
  double torque_limit = 250.0;  // |u_i| <= torque_limit [N m]
  double gravity = 9.81;

  double total_mass() const { return torso_mass + 2 * femur_mass + 2 * tibia_mass; }
  LinkInertia torso() const;
  LinkInertia femur() const;
  LinkInertia tibia() const;
  // Throws std::invalid_argument naming the offending field if a value is not physical.
  void validate() const;
};

}  // namespace pivot
