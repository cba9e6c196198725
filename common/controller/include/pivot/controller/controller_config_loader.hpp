#pragma once
// deploy/config/controller.yaml, beside the controller it configures.
#include <string>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/controller/gait_parameters_loader.hpp"
#include "pivot/controller/walking_controller.hpp"

namespace pivot {

ControllerConfig load_controller_config(const YamlReader& r);
ControllerConfig load_controller_config(const std::string& path);

// The controller a tool or service hosts, by name or file (docs/controller.md "Controllers"):
// `default` (controller.yaml), `paper` (paper.yaml), `alip_footstep` (alip_footstep.yaml),
// `blind` (blind.yaml): any NAME with a deploy/config/NAME.yaml; otherwise a file, as resolve_config.
std::string resolve_controller(const std::string& name_or_file);
// A service's controller: $PIVOT_CONTROLLER if set (pivot up --controller NAME sets it for the
// planner and the MPC alike), else its config's `controller:` key; resolved as resolve_controller.
std::string service_controller(const YamlReader& service_config);

}  // namespace pivot
