// The ground as the live view draws it (common/viz/include/pivot/viz/terrain_scene.hpp), case by case.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "pivot/viz/terrain_scene.hpp"

using namespace pivot;
using viz::TerrainWindow;
using viz::TerrainWindowTracker;

namespace {

Terrain step_and_patch() {
  Terrain t;
  t.steps.push_back({2.0, -0.05});
  t.friction.push_back({1.0, 3.0, -0.5, 0.5, 0.3});
  t.friction.push_back({20.0, 21.0, -1.0, 1.0, 1.0});  // outside the first window
  return t;
}

}  // namespace

TEST(TerrainWindowTracker, ANewWindowAtTheStartAndWhenTheRobotNearsItsFarEndOrLeavesIt) {
  const Terrain t = step_and_patch();
  TerrainWindowTracker w(t, 8, 2, 1.2, 0.1);
  const auto first = w.update(0.0, 0.0);
  ASSERT_TRUE(first);
  EXPECT_DOUBLE_EQ(first->x0, -2.0);  // the terrain's x_min; 2 m behind would be the same
  EXPECT_DOUBLE_EQ(first->x1, 6.0);
  EXPECT_DOUBLE_EQ(first->y0, -1.2);
  EXPECT_DOUBLE_EQ(first->y1, 1.2);
  EXPECT_FALSE(w.update(3.0, 0.3));      // inside, more than 2 m from the far end
  const auto next = w.update(4.1, 0.0);  // within 2 m of x1 = 6
  ASSERT_TRUE(next);
  EXPECT_DOUBLE_EQ(next->x0, 2.1);
  EXPECT_DOUBLE_EQ(next->x1, 10.1);
  EXPECT_TRUE(w.update(-1.0, 0.0)) << "back behind the window: a seek in a recording";
  EXPECT_TRUE(w.update(-1.0, 2.0)) << "beside it";
}

TEST(TerrainScene, HeightsAsIndexedTrianglesAndThePatchesInTheWindowAsBoxes) {
  const Terrain t = step_and_patch();
  const TerrainWindow w{0.0, 4.0, -1.0, 1.0, 0.5};
  const auto j = nlohmann::json::parse(viz::terrain_scene_json(t, w, 1'500'000'000));
  const auto& e = j["entities"][0];
  EXPECT_EQ(e["id"], "terrain");
  EXPECT_EQ(e["frame_id"], "world");
  EXPECT_EQ(e["timestamp"]["sec"], 1);
  EXPECT_EQ(e["timestamp"]["nsec"], 500'000'000);
  ASSERT_EQ(e["triangles"].size(), 1u);
  const auto& tri = e["triangles"][0];
  const int n = 8, m = 4;  // cells of 0.5 m
  ASSERT_EQ(tri["points"].size(), static_cast<std::size_t>((n + 1) * (m + 1)));
  ASSERT_EQ(tri["indices"].size(), static_cast<std::size_t>(6 * n * m));
  for (const auto& p : tri["points"]) EXPECT_DOUBLE_EQ(p["z"].get<double>(), t.height(p["x"].get<double>(), p["y"].get<double>()));
  EXPECT_DOUBLE_EQ(tri["points"][n]["z"].get<double>(), -0.05) << "x = 4 m: past the step down at 2 m";
  // The first triangle is counter-clockwise seen from above (its normal points up)
  const auto pt = [&](int k) {
    const auto& p = tri["points"][tri["indices"][k].get<int>()];
    return Eigen::Vector3d(p["x"].get<double>(), p["y"].get<double>(), p["z"].get<double>());
  };
  EXPECT_GT((pt(1) - pt(0)).cross(pt(2) - pt(0)).z(), 0);
  for (const auto& i : tri["indices"]) EXPECT_LT(i.get<std::size_t>(), tri["points"].size());
  ASSERT_EQ(e["cubes"].size(), 1u) << "only the patch within the window";
  const auto& c = e["cubes"][0];
  EXPECT_DOUBLE_EQ(c["size"]["x"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(c["size"]["y"].get<double>(), 1.0);
  EXPECT_NEAR(c["pose"]["position"]["x"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(c["pose"]["position"]["z"].get<double>(), t.height(2.0, 0.0) + 0.0005, 1e-4) << "1 mm proud: its centre 0.5 mm up";
}

TEST(TerrainScene, FlatGroundHasNoTriangleListAndAWideWindowIsSampledCoarser) {
  Terrain flat;
  flat.friction.push_back({1.0, 2.0, -1.0, 1.0, 0.5});
  const auto j = nlohmann::json::parse(viz::terrain_scene_json(flat, {0, 4, -1, 1, 0.1}, 0));
  EXPECT_TRUE(j["entities"][0]["triangles"].empty());
  EXPECT_EQ(j["entities"][0]["cubes"].size(), 1u);
  Terrain rough;
  rough.rough.push_back({0, 60, 0.02, 0.4, 1});
  const auto wide = nlohmann::json::parse(viz::terrain_scene_json(rough, {0, 60, -3, 3, 0.01}, 0));
  EXPECT_LE(wide["entities"][0]["triangles"][0]["points"].size(), 40000u);
  EXPECT_GT(wide["entities"][0]["triangles"][0]["points"].size(), 10000u);
}
