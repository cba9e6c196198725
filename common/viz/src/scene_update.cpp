#include "pivot/viz/scene_update.hpp"

#include <cstdio>
#include <sstream>

namespace pivot::viz {

const char* const kSceneUpdateSchemaName = "foxglove.SceneUpdate";

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", std::isfinite(v) ? v : 0.0);
  return b;
}
std::string v3(const Eigen::Vector3d& v) { return "{\"x\":" + num(v.x()) + ",\"y\":" + num(v.y()) + ",\"z\":" + num(v.z()) + "}"; }
std::string quat(const Eigen::Quaterniond& q) {
  return "{\"x\":" + num(q.x()) + ",\"y\":" + num(q.y()) + ",\"z\":" + num(q.z()) + ",\"w\":" + num(q.w()) + "}";
}
std::string pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return "{\"position\":" + v3(p) + ",\"orientation\":" + quat(q) + "}";
}
std::string color(double r, double g, double b, double a) {
  return "{\"r\":" + num(r) + ",\"g\":" + num(g) + ",\"b\":" + num(b) + ",\"a\":" + num(a) + "}";
}
std::string primitive(const LinkPrimitive& l, const std::string& rgba) {
  return "{\"pose\":" + pose(l.center, l.orientation) + ",\"size\":" + v3(l.size) + ",\"color\":" + rgba + "}";
}

}  // namespace

LinkPrimitive link_primitive(const GroundTruthSample& g, const RobotParameters& p, int l) {
  const BodyState& b = g.bodies[l];
  LinkPrimitive out;
  out.orientation = Eigen::Quaterniond(b.R).normalized();
  if (l == 0) {  // torso
    out.center = b.p;
    out.size = p.torso_box;
    return out;
  }
  const bool femur = l == 1 || l == 3;
  const double length = femur ? p.femur_length : p.tibia_length, com = femur ? p.femur_com : p.tibia_com;
  const double radius = femur ? p.femur_radius : p.tibia_radius;
  out.center = b.p + b.R * Eigen::Vector3d(0, 0, com - length / 2);  // upper joint at +com along body z
  out.size = Eigen::Vector3d(2 * radius, 2 * radius, length);
  return out;
}

std::string scene_update_json(const GroundTruthSample& g, const RobotParameters& p, bool flat_ground) {
  const std::int64_t sec = g.stamp_ns / 1000000000, nsec = g.stamp_ns % 1000000000;
  const std::string stamp = "{\"sec\":" + std::to_string(sec) + ",\"nsec\":" + std::to_string(nsec) + "}";
  const std::string right = color(0.85, 0.33, 0.10, 1), left = color(0.0, 0.45, 0.74, 1);
  std::ostringstream cubes, cylinders;
  cubes << primitive(link_primitive(g, p, 0), g.fallen ? color(0.8, 0.1, 0.1, 1) : color(0.6, 0.6, 0.65, 1));
  for (int l = 1; l < 5; ++l) cylinders << (l > 1 ? "," : "") << primitive(link_primitive(g, p, l), l <= 2 ? right : left);
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  // The ground (a thin slab under the pivot) and the stance foot.
  const Eigen::Vector3d ground_center(g.frame.origin.x(), g.frame.origin.y(), -0.005);
  if (flat_ground)
    cubes << ",{\"pose\":" << pose(ground_center, id) << ",\"size\":" << v3(Eigen::Vector3d(6, 3, 0.01))
          << ",\"color\":" << color(0.55, 0.6, 0.55, 1) << "}";
  const std::string spheres = "{\"pose\":" + pose(g.frame.origin, id) + ",\"size\":" + v3(Eigen::Vector3d::Constant(0.06)) +
                              ",\"color\":" + (g.stance == Leg::Right ? right : left) + "}";
  std::ostringstream o;
  o << "{\"deletions\":[],\"entities\":[{\"timestamp\":" << stamp
    << ",\"frame_id\":\"world\",\"id\":\"robot\",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,"
    << "\"metadata\":[{\"key\":\"step\",\"value\":\"" << g.step_index << "\"},{\"key\":\"stance\",\"value\":\"" << leg_name(g.stance)
    << "\"}],\"arrows\":[],\"cubes\":[" << cubes.str() << "],\"spheres\":[" << spheres << "],\"cylinders\":[" << cylinders.str()
    << "],\"lines\":[],\"triangles\":[],\"texts\":[],\"models\":[]}]}";
  return o.str();
}

const std::string& scene_update_json_schema() {
  static const std::string s = [] {
    const std::string vec3 = R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
    const std::string quat =
        R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}})";
    const std::string pose = R"({"type":"object","properties":{"position":)" + vec3 + R"(,"orientation":)" + quat + "}}";
    const std::string color =
        R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
    const std::string prim =
        R"({"type":"array","items":{"type":"object","properties":{"pose":)" + pose + R"(,"size":)" + vec3 + R"(,"color":)" + color + "}}}";
    const std::string time = R"({"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}})";
    const std::string empty = R"({"type":"array","items":{}})";
    return R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":)" + empty +
           R"(,"entities":{"type":"array","items":{"type":"object","properties":{"timestamp":)" + time +
           R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + time +
           R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array","items":{"type":"object","properties":{"key":{"type":"string"},"value":{"type":"string"}}}},"arrows":)" +
           empty + R"(,"cubes":)" + prim + R"(,"spheres":)" + prim + R"(,"cylinders":)" + prim + R"(,"lines":)" + empty +
           R"(,"triangles":)" + empty + R"(,"texts":)" + empty + R"(,"models":)" + empty + "}}}}}";
  }();
  return s;
}

}  // namespace pivot::viz
