#pragma once
// Physical joints (encoders, motors) <-> the paper's actuated coordinates q3..q8 (u1..u6).
// Physical order: right hip roll, right hip pitch, right knee, left hip roll, left hip pitch,
// left knee. Physical hip: femur = torso * Rx(roll) * Ry(pitch); knee: tibia = femur * Ry(knee).
// The map is a signed permutation (orthogonal), identical for angles, rates and torques.
#include "pivot/model/body_states.hpp"

namespace pivot {

using JointVector = Eigen::Matrix<double, kNumActuated, 1>;
enum PhysicalJoint : int { kRightHipRoll = 0, kRightHipPitch, kRightKnee, kLeftHipRoll, kLeftHipPitch, kLeftKnee };
const char* physical_joint_name(int joint);

// physical = P(stance) * actuated, actuated = P(stance)^T * physical.
Eigen::Matrix<double, kNumActuated, kNumActuated> joint_permutation(Leg stance);
inline JointVector physical_from_actuated(const JointVector& a, Leg stance) { return joint_permutation(stance) * a; }
inline JointVector actuated_from_physical(const JointVector& p, Leg stance) { return joint_permutation(stance).transpose() * p; }

// Encoder angles and rates of the physical joints from world bodies.
struct JointReadings {
  JointVector position = JointVector::Zero();
  JointVector velocity = JointVector::Zero();
};
JointReadings joint_readings(const RobotBodies& bodies);

}  // namespace pivot
