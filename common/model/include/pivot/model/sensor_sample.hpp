#pragma once
// Sensor readings of the robot (SensorState without the DDS header), hardware-shaped.
#include "pivot/model/joint_map.hpp"

namespace pivot {

// What a real robot's sensors report (SensorState without the DDS header).
struct SensorSample {
  JointVector joint_position = JointVector::Zero();
  JointVector joint_velocity = JointVector::Zero();
  JointVector joint_torque = JointVector::Zero();
  Eigen::Quaterniond imu_orientation = Eigen::Quaterniond::Identity();  // torso -> world
  Eigen::Vector3d imu_angular_velocity = Eigen::Vector3d::Zero();       // torso frame
  Eigen::Vector3d imu_linear_acceleration = Eigen::Vector3d::Zero();    // specific force, torso frame
  bool foot_contact[2] = {false, false};                                // right, left
  double foot_normal_force[2] = {0, 0};
};

}  // namespace pivot
