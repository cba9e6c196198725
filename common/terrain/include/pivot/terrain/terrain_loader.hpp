#pragma once
// terrain.yaml: the ground's features (docs/terrain.md). Every count and value is bounded
// (Terrain::validate); unknown keys are refused by name.
#include <string>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/terrain/terrain.hpp"

namespace pivot {

Terrain load_terrain(const YamlReader& r);
Terrain load_terrain_file(const std::string& path);

}  // namespace pivot
