#pragma once
// deploy/config/robot.yaml, beside the model it configures.
#include <string>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/model/robot_parameters.hpp"
#include "pivot/model/stance_frame.hpp"

namespace pivot {

// Unknown keys and invalid values are ConfigErrors naming the file and key.
RobotParameters load_robot_parameters(const YamlReader& r);
RobotParameters load_robot_parameters(const std::string& path);
// A `right` / `left` value.
Leg parse_leg(const YamlReader& r, const std::string& key);

}  // namespace pivot
