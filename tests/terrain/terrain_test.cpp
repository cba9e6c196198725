// The terrain (pivot/terrain/terrain.hpp): heights, friction patches, the sampled grid and
// terrain.yaml's loader, case by case.
#include "pivot/terrain/terrain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pivot/terrain/terrain_loader.hpp"

namespace pivot {
namespace {

Terrain parse(const std::string& text) { return load_terrain(YamlReader::from_string(text, "terrain.yaml")); }

TEST(Terrain, FlatWithoutHeightFeatures) {
  Terrain t;
  EXPECT_TRUE(t.flat());
  EXPECT_EQ(t.height(3.0, -1.0), 0.0);
  t.friction.push_back(FrictionPatch{1, 2, -1, 1, 0.3});
  EXPECT_TRUE(t.flat());  // friction alone keeps the ground a plane
}

TEST(Terrain, ASlopeRisesAtItsAngleAndKeepsItsHeightAfterItsEnd) {
  Terrain t;
  t.slopes.push_back(TerrainSlope{1.0, 3.0, 10 * M_PI / 180});
  EXPECT_FALSE(t.flat());
  EXPECT_EQ(t.height(0.5, 0), 0.0);
  EXPECT_NEAR(t.height(2.0, 0.7), std::tan(10 * M_PI / 180), 1e-12);
  EXPECT_NEAR(t.height(5.0, 0), 2 * std::tan(10 * M_PI / 180), 1e-12);
  t.slopes[0].to_x = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(t.height(5.0, 0), 4 * std::tan(10 * M_PI / 180), 1e-12);
}

TEST(Terrain, StepsAddTheirHeightsFromTheirEdge) {
  Terrain t;
  t.steps = {TerrainStep{1.0, 0.05}, TerrainStep{2.0, -0.08}};
  EXPECT_EQ(t.height(0.999, 0), 0.0);
  EXPECT_NEAR(t.height(1.0, 0), 0.05, 1e-15);
  EXPECT_NEAR(t.height(2.5, 3), -0.03, 1e-15);
}

TEST(Terrain, RoughGroundIsSeededBoundedAndFadedAtItsEnds) {
  Terrain a;
  a.rough.push_back(TerrainRough{1.0, 9.0, 0.02, 0.3, 7});
  Terrain b = a;
  b.rough[0].seed = 8;
  double max_abs = 0, differs = 0;
  for (int k = 0; k < 2000; ++k) {
    const double x = 1.0 + 8.0 * k / 2000.0, y = std::sin(k) * 1.5;
    const double z = a.height(x, y);
    max_abs = std::max(max_abs, std::abs(z));
    EXPECT_EQ(z, a.height(x, y));  // deterministic
    differs = std::max(differs, std::abs(z - b.height(x, y)));
  }
  EXPECT_LE(max_abs, 0.02);
  EXPECT_GT(max_abs, 0.01);   // the relief is there, near its amplitude
  EXPECT_GT(differs, 0.005);  // another seed, another ground
  EXPECT_EQ(a.height(0.9, 0), 0.0);
  EXPECT_NEAR(a.height(1.0 + 1e-6, 0.2), 0.0, 1e-6);  // faded in
  EXPECT_NEAR(a.height(9.0 - 1e-6, 0.2), 0.0, 1e-6);  // and out
  // Continuous: no jumps between lattice cells (a foot must not meet a wall).
  for (int k = 0; k < 4000; ++k) {
    const double x = 1.0 + 8.0 * k / 4000.0;
    EXPECT_LT(std::abs(a.height(x + 1e-4, 0.37) - a.height(x, 0.37)), 1e-4 * 0.02 * 3 / 0.3 * 1.6 + 1e-12);
  }
}

TEST(Terrain, TheLastPatchHoldingAPointGivesItsFriction) {
  Terrain t;
  t.friction = {FrictionPatch{1, 5, -1, 1, 0.3}, FrictionPatch{2, 3, 0, 1, 1.0}};
  EXPECT_EQ(t.friction_at(0.5, 0, 0.7), 0.7);
  EXPECT_EQ(t.friction_at(1.5, 0, 0.7), 0.3);
  EXPECT_EQ(t.friction_at(2.5, 0.5, 0.7), 1.0);
  EXPECT_EQ(t.friction_at(2.5, -0.5, 0.7), 0.3);
  EXPECT_EQ(t.friction_at(2.5, 1.5, 0.7), 0.7);
}

TEST(Terrain, TheGridSamplesTheHeightsRowMajorInY) {
  Terrain t;
  t.slopes.push_back(TerrainSlope{0, std::numeric_limits<double>::infinity(), 5 * M_PI / 180});
  t.rough.push_back(TerrainRough{0, 2, 0.01, 0.2, 3});
  t.x_min = -0.5, t.x_max = 2.0, t.y_min = -0.4, t.y_max = 0.4;
  t.resolution = 0.05;
  const HeightGrid g = sample_heights(t);
  EXPECT_EQ(g.nx, 51);
  EXPECT_EQ(g.ny, 17);
  ASSERT_EQ(g.z.size(), 51u * 17u);
  for (int j = 0; j < g.ny; j += 4)
    for (int i = 0; i < g.nx; i += 7) EXPECT_EQ(g.at(i, j), t.height(-0.5 + i * 0.05, -0.4 + j * 0.05));
}

TEST(TerrainFile, ReadsEveryKindOfFeature) {
  const Terrain t = parse(
      "extent: {x: [-1, 30], y: [-2, 2]}\n"
      "resolution: 0.01\n"
      "features:\n"
      "  - slope: {from_x: 1, angle_deg: -10}\n"
      "  - step: {x: 4, height: 0.05}\n"
      "  - rough: {from_x: 5, to_x: 9, amplitude: 0.02, wavelength: 0.4, seed: 3}\n"
      "  - friction: {from_x: 2, to_x: 3, y: [-0.5, 0.5], mu: 0.3}\n");
  ASSERT_EQ(t.slopes.size(), 1u);
  EXPECT_NEAR(t.slopes[0].angle, -10 * M_PI / 180, 1e-15);
  EXPECT_TRUE(std::isinf(t.slopes[0].to_x));
  ASSERT_EQ(t.steps.size(), 1u);
  EXPECT_EQ(t.steps[0].height, 0.05);
  ASSERT_EQ(t.rough.size(), 1u);
  EXPECT_EQ(t.rough[0].seed, 3u);
  EXPECT_EQ(t.rough[0].wavelength, 0.4);
  ASSERT_EQ(t.friction.size(), 1u);
  EXPECT_EQ(t.friction[0].y_min, -0.5);
  EXPECT_EQ(t.x_min, -1);
  EXPECT_EQ(t.y_max, 2);
  EXPECT_EQ(t.resolution, 0.01);
  EXPECT_TRUE(parse("features: []\n").flat());
  EXPECT_TRUE(parse("{}\n").flat());
}

TEST(TerrainFile, RefusesByNameWhatIsOutOfRangeOrMisspelt) {
  auto refused = [](const std::string& text, const std::string& word) {
    try {
      parse(text);
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << text;
  };
  refused("features:\n  - slope: {angle_deg: 45}\n", "angle_deg");
  refused("features:\n  - slope: {angle: 5}\n", "angle");
  refused("features:\n  - step: {x: 1, height: 0.9}\n", "step.height");
  refused("features:\n  - step: {x: .nan, height: 0.05}\n", "step.x");
  refused("features:\n  - rough: {from_x: 1, to_x: 0, amplitude: 0.01}\n", "rough.from_x");
  refused("features:\n  - rough: {from_x: 0, to_x: 1, amplitude: 0.01, seed: -1}\n", "seed");
  refused("features:\n  - friction: {from_x: 0, to_x: 1, mu: 0}\n", "mu");
  refused("features:\n  - stair: {x: 1}\n", "stair");
  refused("features:\n  - {step: {x: 1, height: 0.01}, slope: {angle_deg: 1}}\n", "features[0]");
  refused("features: {step: 1}\n", "features");
  refused("resolution: 0.001\n", "resolution");
  refused("extent: {x: [0, 1000], y: [-1000, 1000]}\nresolution: 0.01\nfeatures:\n  - step: {x: 1, height: 0.01}\n", "samples");
  refused("extent: {x: [5, 1]}\n", "extent.x");
  refused("features:\n  - step: [1, 2]\n", "step");
  std::string many = "features:\n";
  for (int k = 0; k < 65; ++k) many += "  - step: {x: " + std::to_string(k) + ", height: 0.01}\n";
  refused(many, "at most 64");
}

// Found by fuzz_plant_physics: a map or a list as a key (YAML's `? ...` complex keys) escaped the
// strict reader as a yaml-cpp conversion error; every config file is read by it.
TEST(TerrainFile, AKeyThatIsNotPlainTextIsAConfigError) {
  EXPECT_THROW(parse("? {features: []}\n: 1\n"), ConfigError);
  EXPECT_THROW(parse("? [a, b]\n: 1\n"), ConfigError);
  try {
    parse("features:\n  - ? {friction: 1}\n    : 2\n");
    FAIL() << "a map as a key was taken";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not plain text"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pivot
