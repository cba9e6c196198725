#pragma once
// Command-line and config plumbing shared by the one-process analysis tools.
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>

#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/plant/plant_config_loader.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/initial_state/initial_states_config.hpp"

namespace pivot::analysis {

struct Setup {
  RobotParameters robot;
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
  return s;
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
