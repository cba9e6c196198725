#include "pivot/terrain/terrain_loader.hpp"

#include <cmath>
#include <limits>

namespace pivot {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr std::size_t kMaxEntries = 256;  // `features:` entries read before the per-kind bounds apply

void range(const YamlReader& r, const std::string& key, double* lo, double* hi) {
  const Eigen::VectorXd v = r.vector(key, 2);
  *lo = v(0);
  *hi = v(1);
}

Terrain read_terrain(const YamlReader& r);

}  // namespace

Terrain load_terrain(const YamlReader& r) {
  try {
    return read_terrain(r);
  } catch (const YAML::Exception& e) {
    throw ConfigError(r.origin() + ": " + e.what());
  }
}

namespace {

Terrain read_terrain(const YamlReader& r) {
  r.only_keys({"extent", "resolution", "features"});
  Terrain t;
  if (r.has("extent")) {
    const YamlReader e = r.child("extent");
    e.only_keys({"x", "y"});
    if (e.has("x")) range(e, "x", &t.x_min, &t.x_max);
    if (e.has("y")) range(e, "y", &t.y_min, &t.y_max);
  }
  t.resolution = r.number("resolution", t.resolution);
  if (r.has("features")) {
    const YAML::Node list = r.node()["features"];
    if (!list.IsSequence()) r.fail("features", "must be a list of {slope|step|rough|friction: {...}}");
    if (list.size() > kMaxEntries) r.fail("features", "at most " + std::to_string(kMaxEntries) + " entries");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string at = "features[" + std::to_string(k) + "]";
      if (!list[k].IsMap() || list[k].size() != 1) r.fail(at, "must hold one of slope, step, rough, friction");
      const YamlReader item(list[k], r.origin(), at);
      item.only_keys({"slope", "step", "rough", "friction"});
      const std::string kind = item.keys().front();
      const YamlReader f = item.child(kind);
      if (kind == "slope") {
        f.only_keys({"from_x", "to_x", "angle_deg"});
        TerrainSlope s;
        s.from_x = f.number("from_x", 0);
        s.to_x = f.number("to_x", std::numeric_limits<double>::infinity());
        s.angle = f.number("angle_deg") * kDeg;
        t.slopes.push_back(s);
      } else if (kind == "step") {
        f.only_keys({"x", "height"});
        t.steps.push_back(TerrainStep{f.number("x"), f.number("height")});
      } else if (kind == "rough") {
        f.only_keys({"from_x", "to_x", "amplitude", "wavelength", "seed"});
        TerrainRough g;
        g.from_x = f.number("from_x");
        g.to_x = f.number("to_x");
        g.amplitude = f.number("amplitude");
        g.wavelength = f.number("wavelength", g.wavelength);
        const long seed = f.integer("seed", 1);
        if (seed < 0) f.fail("seed", "must be >= 0");
        g.seed = static_cast<std::uint64_t>(seed);
        t.rough.push_back(g);
      } else {
        f.only_keys({"from_x", "to_x", "y", "mu"});
        FrictionPatch p;
        p.from_x = f.number("from_x");
        p.to_x = f.number("to_x");
        if (f.has("y")) range(f, "y", &p.y_min, &p.y_max);
        p.mu = f.number("mu");
        t.friction.push_back(p);
      }
    }
  }
  return r.validated(t);
}

}  // namespace

Terrain load_terrain_file(const std::string& path) { return load_terrain(YamlReader::from_file(path)); }

}  // namespace pivot
