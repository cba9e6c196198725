#include "pivot/model/joint_map.hpp"

#include <cmath>

namespace pivot {

const char* physical_joint_name(int joint) {
  static const char* names[] = {"right_hip_roll", "right_hip_pitch", "right_knee", "left_hip_roll", "left_hip_pitch", "left_knee"};
  return (joint >= 0 && joint < kNumActuated) ? names[joint] : "?";
}

Eigen::Matrix<double, kNumActuated, kNumActuated> joint_permutation(Leg stance) {
  // Actuated index a = 0..5 is q3..q8. Stance leg: q3 = -knee, q4 = -hip pitch,
  // q5 = -sigma hip roll; swing leg: q6 = sigma hip roll, q7 = hip pitch, q8 = knee.
  const double s = stance == Leg::Right ? 1.0 : -1.0;
  const int st = stance == Leg::Right ? 0 : 3;  // first physical joint of the stance leg
  const int sw = 3 - st;
  Eigen::Matrix<double, kNumActuated, kNumActuated> P = Eigen::Matrix<double, kNumActuated, kNumActuated>::Zero();
  P(st + 2, 0) = -1;  // stance knee <- q3
  P(st + 1, 1) = -1;  // stance hip pitch <- q4
  P(st + 0, 2) = -s;  // stance hip roll <- q5
  P(sw + 0, 3) = s;   // swing hip roll <- q6
  P(sw + 1, 4) = 1;   // swing hip pitch <- q7
  P(sw + 2, 5) = 1;   // swing knee <- q8
  return P;
}

JointReadings joint_readings(const RobotBodies& bodies) {
  JointReadings r;
  const BodyState& torso = bodies[kPhysTorso];
  const int femurs[2] = {kPhysRightFemur, kPhysLeftFemur};
  const int tibias[2] = {kPhysRightTibia, kPhysLeftTibia};
  for (int leg = 0; leg < 2; ++leg) {
    const BodyState& f = bodies[femurs[leg]];
    const BodyState& t = bodies[tibias[leg]];
    const Eigen::Matrix3d hip = torso.R.transpose() * f.R;  // Rx(roll) Ry(pitch)
    const Eigen::Matrix3d knee = f.R.transpose() * t.R;     // Ry(knee)
    r.position(3 * leg + 0) = std::atan2(hip(2, 1), hip(1, 1));
    r.position(3 * leg + 1) = std::atan2(hip(0, 2), hip(0, 0));
    r.position(3 * leg + 2) = std::atan2(knee(0, 2), knee(0, 0));
    const Eigen::Vector3d w_hip = f.w - torso.w;
    r.velocity(3 * leg + 0) = w_hip.dot(torso.R * Eigen::Vector3d::UnitX());
    r.velocity(3 * leg + 1) = w_hip.dot(f.R * Eigen::Vector3d::UnitY());
    r.velocity(3 * leg + 2) = (t.w - f.w).dot(f.R * Eigen::Vector3d::UnitY());
  }
  return r;
}

}  // namespace pivot
