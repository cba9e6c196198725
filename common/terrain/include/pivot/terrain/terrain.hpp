#pragma once
// The ground the plants simulate (deploy/config/terrain.yaml, docs/terrain.md): slopes, steps,
// seeded rough ground and friction patches, in the world frame of the walk's start (x ahead,
// z up). Both plants build their ground from it; the controller and the estimator never read
// it (blind walking).
//
// Behaviour (tests/terrain/terrain_test.cpp):
//   height(x, y) = sum of the slopes' rises, the steps' heights and the rough patches' relief;
//   0 everywhere for a terrain without height features (flat()).
//   A slope rises at tan(angle) from from_x to to_x and keeps its height after to_x.
//   A step adds its height for x >= its x.
//   A rough patch is seeded value noise on a lattice of `wavelength`, within +-amplitude,
//   faded in and out over one wavelength at its ends: the same seed gives the same ground.
//   friction(x, y, base) is the mu of the last patch that holds (x, y), else base.
#include <cstdint>
#include <limits>
#include <vector>

namespace pivot {

struct TerrainSlope {
  double from_x = 0;
  double to_x = std::numeric_limits<double>::infinity();
  double angle = 0;  // [rad], positive uphill along +x
};

struct TerrainStep {
  double x = 0;
  double height = 0;  // [m], positive up
};

struct TerrainRough {
  double from_x = 0, to_x = 0;
  double amplitude = 0;     // [m]
  double wavelength = 0.3;  // the lattice's spacing [m]
  std::uint64_t seed = 1;
};

struct FrictionPatch {
  double from_x = 0, to_x = 0;
  double y_min = -std::numeric_limits<double>::infinity(), y_max = std::numeric_limits<double>::infinity();
  double mu = 0.7;
};

struct Terrain {
  std::vector<TerrainSlope> slopes;
  std::vector<TerrainStep> steps;
  std::vector<TerrainRough> rough;
  std::vector<FrictionPatch> friction;
  // The region a plant builds as a height field (a terrain with height features): beyond it
  // there is no ground.
  double x_min = -2, x_max = 60, y_min = -3, y_max = 3;
  double resolution = 0.02;  // the height field's sample spacing [m]

  bool flat() const { return slopes.empty() && steps.empty() && rough.empty(); }
  double height(double x, double y) const;
  double friction_at(double x, double y, double base) const;
  bool inside(double x, double y) const { return x >= x_min && x <= x_max && y >= y_min && y <= y_max; }
  // Throws std::invalid_argument naming the field when a value is out of range (bounds in
  // terrain.cpp: the counts, the angles, the heights and the grid's size).
  void validate() const;
};

// A terrain's heights sampled on its grid, row-major in y: at(i, j) = height(x_min + i dx,
// y_min + j dx), i < nx, j < ny. What both plants' height fields are built from.
struct HeightGrid {
  double x0 = 0, y0 = 0, dx = 0;
  int nx = 0, ny = 0;
  std::vector<double> z;
  double at(int i, int j) const { return z[static_cast<std::size_t>(j) * nx + i]; }
};
HeightGrid sample_heights(const Terrain& t);

}  // namespace pivot
