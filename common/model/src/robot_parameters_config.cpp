#include "pivot/model/robot_parameters_config.hpp"

namespace pivot {
namespace {

void load_leg_link(const YamlReader& link, double& mass, double& length, double& com, double& radius) {
  link.only_keys({"mass", "length", "com", "radius"});
  mass = link.number("mass");
  length = link.number("length");
  com = link.number("com");
  radius = link.number("radius");
}

}  // namespace

RobotParameters load_robot_parameters(const YamlReader& r) {
  r.only_keys({"torso", "femur", "tibia", "hip_half_width", "torque_limit", "gravity"});
  RobotParameters p;
  const YamlReader torso = r.child("torso");
  torso.only_keys({"mass", "box", "com_height"});
  p.torso_mass = torso.number("mass");
  p.torso_box = torso.vector("box", 3);
  p.torso_com_height = torso.number("com_height");
  p.hip_half_width = r.number("hip_half_width");
  load_leg_link(r.child("femur"), p.femur_mass, p.femur_length, p.femur_com, p.femur_radius);
  load_leg_link(r.child("tibia"), p.tibia_mass, p.tibia_length, p.tibia_com, p.tibia_radius);
  p.torque_limit = r.number("torque_limit");
  p.gravity = r.number("gravity", p.gravity);
  return r.validated(p);
}

RobotParameters load_robot_parameters(const std::string& path) { return load_robot_parameters(YamlReader::from_file(path)); }

Leg parse_leg(const YamlReader& r, const std::string& key) {
  const std::string s = r.text(key);
  if (s == "right") return Leg::Right;
  if (s == "left") return Leg::Left;
  r.fail(key, "must be 'right' or 'left', got '" + s + "'");
}

}  // namespace pivot
