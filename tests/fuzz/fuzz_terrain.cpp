// libFuzzer: a terrain file (terrain.yaml, docs/terrain.md) as both plants read it. Anything may
// be refused with a ConfigError; nothing may crash, hang or escape as another exception. A terrain
// that loads has finite heights and friction everywhere, and its grid (when small enough to
// sample here) holds its heights.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "pivot/terrain/terrain_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pivot;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Terrain t;
  try {
    t = load_terrain(YamlReader::from_string(text, "terrain.yaml"));
  } catch (const ConfigError&) {
    return 0;
  }
  for (int k = 0; k < 64; ++k) {
    const double x = t.x_min + (t.x_max - t.x_min) * k / 63.0, y = t.y_min + (t.y_max - t.y_min) * ((k * 29) % 64) / 63.0;
    if (!std::isfinite(t.height(x, y)) || !std::isfinite(t.friction_at(x, y, 0.7))) std::abort();
  }
  if (!t.flat() && (t.x_max - t.x_min) * (t.y_max - t.y_min) / (t.resolution * t.resolution) < 2e5) {
    const HeightGrid g = sample_heights(t);
    if (g.z.size() != static_cast<std::size_t>(g.nx) * g.ny) std::abort();
    if (g.at(g.nx - 1, g.ny - 1) != t.height(g.x0 + (g.nx - 1) * g.dx, g.y0 + (g.ny - 1) * g.dx)) std::abort();
  }
  return 0;
}
