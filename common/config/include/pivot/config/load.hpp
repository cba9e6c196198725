#pragma once
// Loading the model's and the plant's configuration files.
#include <map>
#include <string>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/controller/walking_controller.hpp"
#include "pivot/initial_state/initial_state.hpp"
#include "pivot/model/named_state.hpp"
#include "pivot/plant/plant_config.hpp"

namespace pivot {

// The `service:` section every service config has (name, DDS domain, heartbeat period).
struct ServiceSection {
  std::string name;
  int domain = 0;
  double status_period_s = 0.5;
};
ServiceSection load_service_section(const YamlReader& config, const std::string& default_name);

RobotParameters load_robot_parameters(const YamlReader& r);
RobotParameters load_robot_parameters(const std::string& path);
PlantConfig load_plant_config(const YamlReader& r);

// Entries either give q and qd directly or post-impact targets (solved with Ipopt).
InitialStates load_initial_states(const YamlReader& r, const BipedModel& model);
InitialStates load_initial_states(const std::string& path, const BipedModel& model);
Leg parse_leg(const YamlReader& r, const std::string& key);
GaitParameters load_gait_parameters(const YamlReader& r);
ControllerConfig load_controller_config(const YamlReader& r);
ControllerConfig load_controller_config(const std::string& path);

}  // namespace pivot
