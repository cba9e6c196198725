#pragma once
// The robot as Foxglove scene primitives: a `foxglove.SceneUpdate` (JSON encoding) built from
// ground truth (simulation) — torso box, four leg cylinders, the stance foot, the ground — for
// the bridge's scene channel and the live view (docs/tools.md). Pure: no DDS, no sockets.
#include <string>

#include "pivot/model/robot_parameters.hpp"
#include "pivot/plant/ground_truth.hpp"

namespace pivot::viz {

// The scene topic's schema (JSON Schema of the fields written here).
extern const char* const kSceneUpdateSchemaName;  // "foxglove.SceneUpdate"
const std::string& scene_update_json_schema();

// Where each link's primitive sits: torso box at its COM; each leg link a cylinder from joint
// to joint (body z along the link, pointing up), centred midway.
struct LinkPrimitive {
  Eigen::Vector3d center;
  Eigen::Quaterniond orientation;
  Eigen::Vector3d size;  // box: edges; cylinder: diameter, diameter, length
};
LinkPrimitive link_primitive(const GroundTruthSample& g, const RobotParameters& p, int physical_link);

// One SceneUpdate with entity "robot" (frame "world"), with a flat slab of ground under the
// pivot unless `flat_ground` is false (the terrain's own entity draws the ground: terrain_scene.hpp).
std::string scene_update_json(const GroundTruthSample& g, const RobotParameters& p, bool flat_ground = true);

}  // namespace pivot::viz
