#include "pivot/terrain/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pivot {
namespace {

constexpr std::size_t kMaxFeatures = 64;         // per kind
constexpr double kMaxAngle = 30 * M_PI / 180;    // steeper is a wall, not a slope
constexpr double kMaxStep = 0.5;                 // [m]
constexpr double kMaxAmplitude = 0.2;            // [m]
constexpr std::size_t kMaxSamples = 20'000'000;  // the height grid (160 MB of doubles)
constexpr double kMaxExtent = 10'000;            // [m]

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The lattice value at (i, j), uniform in [-1, 1].
double lattice(std::uint64_t seed, long i, long j) {
  const std::uint64_t h = splitmix(splitmix(seed ^ splitmix(static_cast<std::uint64_t>(i))) ^ static_cast<std::uint64_t>(j));
  return 2.0 * (static_cast<double>(h >> 11) * 0x1.0p-53) - 1.0;
}

double smooth(double t) { return t * t * (3 - 2 * t); }

double relief(const TerrainRough& r, double x, double y) {
  if (x <= r.from_x || x >= r.to_x) return 0;
  const double u = x / r.wavelength, v = y / r.wavelength;
  const double fu = std::floor(u), fv = std::floor(v);
  const long i = static_cast<long>(fu), j = static_cast<long>(fv);
  const double a = smooth(u - fu), b = smooth(v - fv);
  const double z0 = lattice(r.seed, i, j) * (1 - a) + lattice(r.seed, i + 1, j) * a;
  const double z1 = lattice(r.seed, i, j + 1) * (1 - a) + lattice(r.seed, i + 1, j + 1) * a;
  const double fade = std::clamp((x - r.from_x) / r.wavelength, 0.0, 1.0) * std::clamp((r.to_x - x) / r.wavelength, 0.0, 1.0);
  return r.amplitude * fade * (z0 * (1 - b) + z1 * b);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

double Terrain::height(double x, double y) const {
  double z = 0;
  for (const TerrainSlope& s : slopes)
    if (x > s.from_x) z += (std::min(x, s.to_x) - s.from_x) * std::tan(s.angle);
  for (const TerrainStep& s : steps)
    if (x >= s.x) z += s.height;
  for (const TerrainRough& r : rough) z += relief(r, x, y);
  return z;
}

double Terrain::friction_at(double x, double y, double base) const {
  double mu = base;
  for (const FrictionPatch& p : friction)
    if (x >= p.from_x && x <= p.to_x && y >= p.y_min && y <= p.y_max) mu = p.mu;
  return mu;
}

void Terrain::validate() const {
  require(slopes.size() <= kMaxFeatures && steps.size() <= kMaxFeatures && rough.size() <= kMaxFeatures && friction.size() <= kMaxFeatures,
          "at most " + std::to_string(kMaxFeatures) + " features of each kind");
  for (const TerrainSlope& s : slopes) {
    require(finite(s.from_x) && std::abs(s.from_x) <= kMaxExtent, "slope.from_x must be finite, within 10 km");
    require(s.to_x > s.from_x && (std::isinf(s.to_x) || s.to_x <= kMaxExtent), "slope.to_x must be above from_x");
    require(finite(s.angle) && std::abs(s.angle) <= kMaxAngle, "slope.angle_deg must be within +-30");
  }
  for (const TerrainStep& s : steps) {
    require(finite(s.x) && std::abs(s.x) <= kMaxExtent, "step.x must be finite, within 10 km");
    require(finite(s.height) && std::abs(s.height) <= kMaxStep, "step.height must be within +-0.5 m");
  }
  for (const TerrainRough& r : rough) {
    require(finite(r.from_x) && finite(r.to_x) && r.to_x > r.from_x && std::abs(r.from_x) <= kMaxExtent && std::abs(r.to_x) <= kMaxExtent,
            "rough.from_x/to_x must be finite, from_x < to_x");
    require(finite(r.amplitude) && r.amplitude >= 0 && r.amplitude <= kMaxAmplitude, "rough.amplitude must be 0 .. 0.2 m");
    require(finite(r.wavelength) && r.wavelength >= 0.05 && r.wavelength <= 10, "rough.wavelength must be 0.05 .. 10 m");
  }
  for (const FrictionPatch& p : friction) {
    require(finite(p.from_x) && finite(p.to_x) && p.to_x > p.from_x, "friction.from_x/to_x must be finite, from_x < to_x");
    require(p.y_max > p.y_min && !std::isnan(p.y_min) && !std::isnan(p.y_max), "friction.y_min must be below y_max");
    require(finite(p.mu) && p.mu >= 0.05 && p.mu <= 2, "friction.mu must be 0.05 .. 2");
  }
  require(finite(x_min) && finite(x_max) && x_max > x_min && std::abs(x_min) <= kMaxExtent && std::abs(x_max) <= kMaxExtent,
          "extent.x must be finite, min < max");
  require(finite(y_min) && finite(y_max) && y_max > y_min && std::abs(y_min) <= kMaxExtent && std::abs(y_max) <= kMaxExtent,
          "extent.y must be finite, min < max");
  require(finite(resolution) && resolution >= 0.005 && resolution <= 0.5, "resolution must be 0.005 .. 0.5 m");
  if (!flat()) {
    const double n = std::floor((x_max - x_min) / resolution + 1) * std::floor((y_max - y_min) / resolution + 1);
    require(n <= static_cast<double>(kMaxSamples), "extent / resolution: more than 20 million height samples");
  }
}

HeightGrid sample_heights(const Terrain& t) {
  t.validate();
  HeightGrid g;
  g.x0 = t.x_min;
  g.y0 = t.y_min;
  g.dx = t.resolution;
  g.nx = static_cast<int>(std::floor((t.x_max - t.x_min) / t.resolution + 1e-9)) + 1;
  g.ny = static_cast<int>(std::floor((t.y_max - t.y_min) / t.resolution + 1e-9)) + 1;
  g.z.resize(static_cast<std::size_t>(g.nx) * g.ny);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.z[static_cast<std::size_t>(j) * g.nx + i] = t.height(g.x0 + i * g.dx, g.y0 + j * g.dx);
  return g;
}

}  // namespace pivot
