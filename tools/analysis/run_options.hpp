#pragma once
// Command-line and config plumbing shared by the one-process analysis tools.
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "pivot/cli/command_line.hpp"

#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/model/robot_scaling.hpp"
#include "pivot/plant/plant_config_loader.hpp"
#include "pivot/plant/plant_service_config.hpp"
#include "pivot/controller/mpc_service_config.hpp"
#include "pivot/sim/walking_simulation.hpp"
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
  if (const std::string t = plant_terrain_path(plant, resolve_config(plant_path)); !t.empty()) set_terrain_file(s.plant, t);
  s.controller = load_controller_config(resolve_controller(controller_path));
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

// The flags every one-process tool that runs the walk takes, on its CLI11 command line.
// --delay-ms: answers reach the plant this long after their sample (pivot::CommandDelay), judged
// by the plant file's arbiter (command timeout, damping, impact anticipation), carrying the
// MPC's anticipated impact answer as the MPC file (mpc.yaml) configures it. Throws ConfigError on a bad value.
inline CommandDelay load_command_delay(double delay_ms, const std::string& plant_path, const std::string& mpc_path, double tick_s) {
  if (!(delay_ms >= 0 && delay_ms <= 200)) throw ConfigError("--delay-ms must be within 0..200 ms");
  CommandDelay d;
  d.ticks = static_cast<int>(std::lround(delay_ms * 1e-3 / tick_s));
  d.arbiter = load_plant_service_config(resolve_config(plant_path)).arbiter;
  d.anticipation_s = load_mpc_service_config(resolve_config(mpc_path)).impact_anticipation_s;
  return d;
}

struct SetupFlags {
  std::string controller = "controller.yaml";
  std::string plant = "plant.yaml";
  std::string engine = "ode";  // ode | model
  std::string plant_robot;
  std::vector<std::string> plant_scale;  // "name=factor" lists, joined
  double speed = 0;                      // 0: controller.yaml's L_y*, L_y-
  std::string contact;                   // "": the plant file's; pinned | frictional
  std::string terrain;                   // "": the plant file's; a terrain file
  std::string noise;                     // "": the plant file's physics.noise; a noise file (deploy/config/noise/; pivot sim --noise)
};

// --controller, --plant, --engine, --speed, and with `model_error` --plant-robot, --plant-scale.
inline void add_setup_flags(CLI::App& app, SetupFlags& f, bool model_error = true) {
  app.add_option("--controller", f.controller, "controller: default | paper | alip_footstep | blind, or a file (deploy/config)")
      ->capture_default_str();
  app.add_option("--plant", f.plant, "plant file (deploy/config): its physics section")->capture_default_str();
  app.add_option("--engine", f.engine, "the plant: ode | model (the paper's hybrid model)")
      ->check(CLI::IsMember({"ode", "model"}))
      ->capture_default_str();
  app.add_option("--speed", f.speed, "L_y* and L_y- for the LIP speed V [m/s] (as pivot gait --speed)")->check(cli::Positive);
  app.add_option("--contact", f.contact, "pinned | frictional: the ODE plant's foot contact, over the plant file's")
      ->check(CLI::IsMember({"pinned", "frictional"}));
  app.add_option("--terrain", f.terrain, "the ground: a terrain file (deploy/config/terrain/*.yaml), over the plant file's");
  if (!model_error) return;
  app.add_option("--plant-robot", f.plant_robot, "the plant simulates this robot file; the controller keeps robot.yaml (model error)");
  app.add_option("--plant-scale", f.plant_scale,
                 "factors on the plant's parameters, e.g. torso_mass=1.1,femur_length=0.95 (torso_mass torso_com_height "
                 "femur_mass femur_length tibia_mass tibia_length hip_half_width)")
      ->delimiter(',');
}

inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

// load_setup with the flags applied (model error, speed). Throws ConfigError naming the problem.
inline Setup load_setup(const SetupFlags& f) {
  Setup s = load_setup(f.controller, f.plant);
  set_plant_robot(s, f.plant_robot, joined(f.plant_scale));
  if (f.speed > 0) set_speed(s, f.speed);
  if (!f.contact.empty()) s.plant.contact = f.contact == "pinned" ? ContactModel::Pinned : ContactModel::Frictional;
  if (!f.noise.empty()) set_noise_file(s.plant, resolve_config(f.noise));
  if (!f.terrain.empty()) {
    set_terrain_file(s.plant, resolve_config(f.terrain));
  } else {
    try {
      s.plant.validate();  // --contact pinned on the plant file's terrain
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("--contact: ") + e.what());
    }
  }
  return s;
}

inline PlantEngine engine_of(const SetupFlags& f) { return f.engine == "model" ? PlantEngine::Model : PlantEngine::Ode; }

inline std::string default_run_dir() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "run/%Y%m%d-%H%M%S", &tm);
  return buf;
}

}  // namespace pivot::analysis
