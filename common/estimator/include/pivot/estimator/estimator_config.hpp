#pragma once
// The `estimator:` section of deploy/config/estimator.yaml, beside the component it configures.
#include "pivot/config/yaml_reader.hpp"
#include "pivot/estimator/state_estimator.hpp"

namespace pivot {

// Unknown keys and invalid values are ConfigErrors naming the file and key.
EstimatorConfig load_estimator_config(const YamlReader& section);

}  // namespace pivot
