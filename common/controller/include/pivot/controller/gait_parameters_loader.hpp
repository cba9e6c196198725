#pragma once
// controller.yaml's `gait:` section (GaitParameters: the step planners' settings), apart from the
// rest of the controller file so it can be fuzzed without the MPC (tests/fuzz/fuzz_gait_parameters).
#include "pivot/config/yaml_reader.hpp"
#include "pivot/controller/gait_parameters.hpp"

namespace pivot {

// Strict keys; a value out of range is a ConfigError naming it (GaitParameters::validate).
GaitParameters load_gait_parameters(const YamlReader& r);

}  // namespace pivot
