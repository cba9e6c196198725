#include "pivot/model/robot_parameters_config.hpp"

namespace pivot {

RobotParameters load_robot_parameters(const YamlReader& r) {
  r.only_keys({"torso", "femur", "tibia", "hip_half_width", "torque_limit", "gravity"});
  RobotParameters p;
  const YamlReader torso = r.child("torso");
  torso.only_keys({"mass", "box", "com_height"});
  p.torso_mass = torso.number("mass");
  p.torso_box = torso.vector("box", 3);
  p.torso_com_height = torso.number("com_height");
  p.hip_half_width = r.number("hip_half_width");
  const YamlReader femur = r.child("femur");
  femur.only_keys({"mass", "length", "com", "radius"});
  p.femur_mass = femur.number("mass");
  p.femur_length = femur.number("length");
  p.femur_com = femur.number("com");
  p.femur_radius = femur.number("radius");
  const YamlReader tibia = r.child("tibia");
  tibia.only_keys({"mass", "length", "com", "radius"});
  p.tibia_mass = tibia.number("mass");
  p.tibia_length = tibia.number("length");
  p.tibia_com = tibia.number("com");
  p.tibia_radius = tibia.number("radius");
  p.torque_limit = r.number("torque_limit");
  p.gravity = r.number("gravity", p.gravity);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.origin() + ": " + e.what());
  }
  return p;
}

RobotParameters load_robot_parameters(const std::string& path) { return load_robot_parameters(YamlReader::from_file(path)); }

Leg parse_leg(const YamlReader& r, const std::string& key) {
  const std::string s = r.text(key);
  if (s == "right") return Leg::Right;
  if (s == "left") return Leg::Left;
  r.fail(key, "must be 'right' or 'left', got '" + s + "'");
}

}  // namespace pivot
