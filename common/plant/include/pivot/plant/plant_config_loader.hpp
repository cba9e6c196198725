#pragma once
// plant.yaml's `physics:` section, beside the plant it configures.
#include <string>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/plant/plant_config.hpp"

namespace pivot {

PlantConfig load_plant_config(const YamlReader& r);
// A sensor noise section (plant.yaml physics.noise, or a noise file of its keys: deploy/config/noise/).
SensorNoise load_sensor_noise(const YamlReader& r);
// A noise file into c.noise, checked with the rest of c. Throws ConfigError naming the file.
void set_noise_file(PlantConfig& c, const std::string& path);
// The terrain file (terrain.yaml) into c.terrain, checked with the rest of c (a terrain with
// height features needs frictional contact). Throws ConfigError naming the file.
void set_terrain_file(PlantConfig& c, const std::string& path);
// plant.yaml's `terrain:` key, relative to plant.yaml's folder; "" when it has none (flat).
std::string plant_terrain_path(const YamlReader& plant_file, const std::string& plant_path);

}  // namespace pivot
