#pragma once
// The stance frame of the paper: origin at the stance pivot, z up, x forward (heading about
// world z), y to the left; mirrored in y for left stance so the model is always a right-stance
// robot (Fig. 1). Maps canonical (model) quantities to the world and back.
#include <Eigen/Dense>

namespace pivot {

enum class Leg { Right = 0, Left = 1 };
inline Leg other(Leg l) { return l == Leg::Right ? Leg::Left : Leg::Right; }
inline const char* leg_name(Leg l) { return l == Leg::Right ? "right" : "left"; }

struct StanceFrame {
  Leg stance = Leg::Right;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // pivot position, world
  double heading = 0;                                // yaw of the frame about world z [rad]

  // +1 for right stance, -1 for left stance (the y mirror).
  double sigma() const { return stance == Leg::Right ? 1.0 : -1.0; }
  Eigen::Matrix3d yaw() const { return Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
  Eigen::Matrix3d mirror() const { return Eigen::Vector3d(1, sigma(), 1).asDiagonal(); }

  // Positions, free vectors, pseudo-vectors (angular velocity, angular momentum), rotations.
  Eigen::Vector3d point_to_world(const Eigen::Vector3d& p) const { return origin + yaw() * (mirror() * p); }
  Eigen::Vector3d vector_to_world(const Eigen::Vector3d& v) const { return yaw() * (mirror() * v); }
  Eigen::Vector3d pseudo_to_world(const Eigen::Vector3d& w) const { return yaw() * (sigma() * (mirror() * w)); }
  Eigen::Matrix3d rotation_to_world(const Eigen::Matrix3d& R) const { return yaw() * mirror() * R * mirror(); }

  Eigen::Vector3d point_from_world(const Eigen::Vector3d& p) const { return mirror() * (yaw().transpose() * (p - origin)); }
  Eigen::Vector3d vector_from_world(const Eigen::Vector3d& v) const { return mirror() * (yaw().transpose() * v); }
  Eigen::Vector3d pseudo_from_world(const Eigen::Vector3d& w) const { return sigma() * (mirror() * (yaw().transpose() * w)); }
  Eigen::Matrix3d rotation_from_world(const Eigen::Matrix3d& R) const { return mirror() * yaw().transpose() * R * mirror(); }
};

}  // namespace pivot
