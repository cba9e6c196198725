#pragma once
// The ground the robot walks on as a `foxglove.SceneUpdate` (JSON encoding, entity "terrain",
// frame "world"), for the bridge's /pivot/terrain channel and the live view (docs/tools.md):
// the terrain's heights over a window around the robot as one triangle list, and its friction
// patches within the window as boxes 1 mm proud of the ground, coloured by mu (as the MJCF
// draws them). Pure: no DDS, no sockets. The controller never reads the terrain; the view does.
//
// Behaviour (tests/viz/terrain_scene_test.cpp):
//   * TerrainWindowTracker::update(x, y): a window `length` long from `behind` behind x and
//     +-half_width about y, at the first call and whenever the robot comes within `behind` of
//     the window's far end or leaves it (a seek back in a recording); nothing otherwise. The
//     window is clipped to the terrain's extent.
//   * terrain_scene_json(): (n+1) x (m+1) vertices at the window's spacing, at the terrain's
//     height; 2 n m triangles by index, counter-clockwise seen from above; a terrain with no
//     height feature has no triangle list (the robot's scene draws the flat ground).
#include <cstdint>
#include <optional>
#include <string>

#include "pivot/terrain/terrain.hpp"

namespace pivot::viz {

struct TerrainWindow {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  double spacing = 0.08;  // [m]
};

class TerrainWindowTracker {
 public:
  explicit TerrainWindowTracker(const Terrain& t, double length = 8, double behind = 2, double half_width = 1.2, double spacing = 0.08);
  std::optional<TerrainWindow> update(double x, double y);

 private:
  const Terrain& terrain_;
  double length_, behind_, half_width_, spacing_;
  std::optional<TerrainWindow> current_;
};

extern const char* const kTerrainSceneTopic;  // "/pivot/terrain"
// One SceneUpdate with the entity "terrain" over `w`; at most 40,000 vertices (a wider window
// is sampled more coarsely).
std::string terrain_scene_json(const Terrain& t, const TerrainWindow& w, std::int64_t stamp_ns);
// The schema of what terrain_scene_json writes (JSON Schema).
const std::string& terrain_scene_json_schema();

}  // namespace pivot::viz
