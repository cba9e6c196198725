#include "pivot/viz/terrain_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace pivot::viz {

const char* const kTerrainSceneTopic = "/pivot/terrain";

namespace {

constexpr int kMaxVertices = 40000;

std::string num(double v) {  // millimetres are enough for the ground
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", std::isfinite(v) ? v : 0.0);
  std::string s = b;
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}
std::string point(double x, double y, double z) { return "{\"x\":" + num(x) + ",\"y\":" + num(y) + ",\"z\":" + num(z) + "}"; }
std::string color(double r, double g, double b) { return "{\"r\":" + num(r) + ",\"g\":" + num(g) + ",\"b\":" + num(b) + ",\"a\":1}"; }
const std::string kIdentityPose = "{\"position\":{\"x\":0,\"y\":0,\"z\":0},\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}}";

// mu 0.3 (slippery: pale blue) .. 1.0 (grippy: dark brown)
std::string friction_color(double mu) {
  const double s = std::clamp((mu - 0.3) / 0.7, 0.0, 1.0);
  return color(0.6 - 0.15 * s, 0.8 - 0.5 * s, 0.95 - 0.8 * s);
}

}  // namespace

TerrainWindowTracker::TerrainWindowTracker(const Terrain& t, double length, double behind, double half_width, double spacing)
    : terrain_(t), length_(length), behind_(behind), half_width_(half_width), spacing_(spacing) {}

std::optional<TerrainWindow> TerrainWindowTracker::update(double x, double y) {
  if (current_ && x >= current_->x0 && x <= current_->x1 - behind_ && y >= current_->y0 && y <= current_->y1) return std::nullopt;
  TerrainWindow w;
  w.x0 = std::max(terrain_.x_min, x - behind_);
  w.x1 = std::min(terrain_.x_max, x - behind_ + length_);
  w.y0 = std::max(terrain_.y_min, y - half_width_);
  w.y1 = std::min(terrain_.y_max, y + half_width_);
  if (w.x1 <= w.x0) w.x1 = w.x0 + spacing_;  // beyond the terrain: one cell
  if (w.y1 <= w.y0) w.y1 = w.y0 + spacing_;
  w.spacing = spacing_;
  current_ = w;
  return w;
}

std::string terrain_scene_json(const Terrain& t, const TerrainWindow& w, std::int64_t stamp_ns) {
  double dx = w.spacing > 0 ? w.spacing : 0.08;
  int n = 1, m = 1;
  for (;;) {  // cells along x and y at dx, at most kMaxVertices vertices
    n = std::max(1, static_cast<int>(std::ceil((w.x1 - w.x0) / dx)));
    m = std::max(1, static_cast<int>(std::ceil((w.y1 - w.y0) / dx)));
    if (static_cast<long>(n + 1) * (m + 1) <= kMaxVertices) break;
    dx *= 1.5;
  }
  std::ostringstream triangles;
  if (!t.flat()) {
    std::ostringstream points, indices;
    for (int j = 0; j <= m; ++j)
      for (int i = 0; i <= n; ++i) {
        const double x = std::min(w.x0 + i * dx, w.x1), y = std::min(w.y0 + j * dx, w.y1);
        points << (i || j ? "," : "") << point(x, y, t.height(x, y));
      }
    bool first = true;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;  // counter-clockwise from above
        indices << (first ? "" : ",") << a << "," << b << "," << d << "," << a << "," << d << "," << c;
        first = false;
      }
    triangles << "{\"pose\":" << kIdentityPose << ",\"points\":[" << points.str() << "],\"color\":" << color(0.5, 0.55, 0.5)
              << ",\"colors\":[],\"indices\":[" << indices.str() << "]}";
  }
  // The friction patches within the window: a box over the patch's part in it, 1 mm proud.
  std::ostringstream cubes;
  bool first = true;
  for (const FrictionPatch& p : t.friction) {
    const double x0 = std::max(p.from_x, w.x0), x1 = std::min(p.to_x, w.x1), y0 = std::max(p.y_min, w.y0), y1 = std::min(p.y_max, w.y1);
    if (x1 <= x0 || y1 <= y0) continue;
    const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2, z = t.height(cx, cy);
    cubes << (first ? "" : ",") << "{\"pose\":{\"position\":" << point(cx, cy, z + 0.0005)
          << ",\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}},\"size\":" << point(x1 - x0, y1 - y0, 0.001)
          << ",\"color\":" << friction_color(p.mu) << "}";
    first = false;
  }
  const std::int64_t sec = stamp_ns / 1000000000, nsec = stamp_ns % 1000000000;
  std::ostringstream o;
  o << "{\"deletions\":[],\"entities\":[{\"timestamp\":{\"sec\":" << sec << ",\"nsec\":" << nsec
    << "},\"frame_id\":\"world\",\"id\":\"terrain\",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,"
    << "\"metadata\":[{\"key\":\"window\",\"value\":\"" << num(w.x0) << " " << num(w.x1) << " " << num(w.y0) << " " << num(w.y1)
    << "\"}],\"arrows\":[],\"cubes\":[" << cubes.str() << "],\"spheres\":[],\"cylinders\":[],\"lines\":[],\"triangles\":["
    << triangles.str() << "],\"texts\":[],\"models\":[]}]}";
  return o.str();
}

const std::string& terrain_scene_json_schema() {
  static const std::string s = [] {
    const std::string vec3 = R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
    const std::string quat =
        R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}})";
    const std::string pose = R"({"type":"object","properties":{"position":)" + vec3 + R"(,"orientation":)" + quat + "}}";
    const std::string color =
        R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
    const std::string cube =
        R"({"type":"array","items":{"type":"object","properties":{"pose":)" + pose + R"(,"size":)" + vec3 + R"(,"color":)" + color + "}}}";
    const std::string tri = R"({"type":"array","items":{"type":"object","properties":{"pose":)" + pose +
                            R"(,"points":{"type":"array","items":)" + vec3 + R"(},"color":)" + color +
                            R"(,"colors":{"type":"array","items":)" + color +
                            R"(},"indices":{"type":"array","items":{"type":"integer"}}}}})";
    const std::string time = R"({"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}})";
    const std::string empty = R"({"type":"array","items":{}})";
    return R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":)" + empty +
           R"(,"entities":{"type":"array","items":{"type":"object","properties":{"timestamp":)" + time +
           R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + time +
           R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array","items":{"type":"object","properties":{"key":{"type":"string"},"value":{"type":"string"}}}},"arrows":)" +
           empty + R"(,"cubes":)" + cube + R"(,"spheres":)" + empty + R"(,"cylinders":)" + empty + R"(,"lines":)" + empty +
           R"(,"triangles":)" + tri + R"(,"texts":)" + empty + R"(,"models":)" + empty + "}}}}}";
  }();
  return s;
}

}  // namespace pivot::viz
