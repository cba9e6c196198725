#pragma once
// Command-line and config plumbing shared by the one-process analysis tools.
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>

#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/model/robot_scaling.hpp"
#include "pivot/plant/plant_config_loader.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/controller/gait_speed.hpp"
#include "pivot/initial_state/initial_states_config.hpp"

namespace pivot::analysis {

struct Setup {
  RobotParameters robot;        // the controller's (robot.yaml)
  RobotParameters plant_robot;  // the plant's: robot.yaml unless --plant-robot / --plant-scale
  PlantConfig plant;
  ControllerConfig controller;
};

// Loads robot.yaml, the physics section of plant.yaml and controller.yaml (each tool loads the
// initial states it needs itself).
inline Setup load_setup(const std::string& controller_path, const std::string& plant_path) {
  Setup s;
  s.robot = load_robot_parameters(resolve_config("robot.yaml"));
  const YamlReader plant = YamlReader::from_file(resolve_config(plant_path));
  if (plant.has("physics")) s.plant = load_plant_config(plant.child("physics"));
  s.controller = load_controller_config(resolve_config(controller_path));
  s.plant_robot = s.robot;
  return s;
}

// Model error in the plant only: its own robot file and/or factors ("torso_mass=1.1,...").
// Throws ConfigError naming the problem.
inline void set_plant_robot(Setup& s, const std::string& robot_file, const std::string& scales) {
  RobotParameters p = robot_file.empty() ? s.robot : load_robot_parameters(resolve_config(robot_file));
  try {
    s.plant_robot = scaled(p, parse_robot_scales(scales));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("--plant-scale: ") + e.what());
  }
}

// --speed V: the controller's L_y* and L_y- for the LIP speed V (gait_speed.hpp, pivot gait --speed).
inline void set_speed(Setup& s, double speed) {
  try {
    s.controller.gait = with_lip_speed(s.controller.gait, speed, s.robot.gravity);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("--speed: ") + e.what());
  }
}

// The flags' help text, the same in every tool that takes them.
inline const char* plant_robot_usage() {
  return "  --plant-robot FILE   the plant simulates this robot file; the controller keeps robot.yaml (model error)\n"
         "  --plant-scale LIST   factors on the plant's parameters, e.g. torso_mass=1.1,femur_length=0.95\n"
         "                       (torso_mass torso_com_height femur_mass femur_length tibia_mass tibia_length hip_half_width)\n";
}

inline std::string default_run_dir() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "run/%Y%m%d-%H%M%S", &tm);
  return buf;
}

}  // namespace pivot::analysis
