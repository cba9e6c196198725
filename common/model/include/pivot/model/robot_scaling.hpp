#pragma once
// Model error as factors on named robot parameters ("torso_mass=1.1"), for a plant that differs
// from the controller's robot.yaml (pivot sim --plant-scale, pivot_plant --robot-scale).
//   *_mass            scales the link's mass (its inertia follows: uniform bodies, docs/robot.md)
//   femur_length,
//   tibia_length      scale the link's length and its COM distance from the proximal joint
//                     (the link stretches uniformly)
//   torso_com_height  scales the torso COM's height above the hip midpoint
//   hip_half_width    scales the hip spacing
#include <string>
#include <vector>

#include "pivot/model/robot_parameters.hpp"

namespace pivot {

struct RobotScale {
  std::string parameter;
  double factor = 1;
};

// The parameter names a RobotScale may use.
const std::vector<std::string>& robot_scale_parameters();
// "name=factor" or several separated by commas; throws std::invalid_argument naming the
// offending term (unknown name, factor not a finite number in (0, 10]).
std::vector<RobotScale> parse_robot_scales(const std::string& text);
// The parameters with every factor applied in order; the result is validated.
RobotParameters scaled(RobotParameters p, const std::vector<RobotScale>& scales);
// "torso_mass=1.1,femur_length=0.95" (the form parse_robot_scales reads), "" for none.
std::string to_string(const std::vector<RobotScale>& scales);

}  // namespace pivot
