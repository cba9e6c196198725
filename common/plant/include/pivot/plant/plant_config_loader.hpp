#pragma once
// plant.yaml's `physics:` section, beside the plant it configures.
#include "pivot/config/yaml_reader.hpp"
#include "pivot/plant/plant_config.hpp"

namespace pivot {

PlantConfig load_plant_config(const YamlReader& r);

}  // namespace pivot
