#pragma once
// deploy/config/controller.yaml, beside the controller it configures.
#include <string>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/controller/walking_controller.hpp"

namespace pivot {

GaitParameters load_gait_parameters(const YamlReader& r);
ControllerConfig load_controller_config(const YamlReader& r);
ControllerConfig load_controller_config(const std::string& path);

}  // namespace pivot
