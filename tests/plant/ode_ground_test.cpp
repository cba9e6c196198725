// The ODE plant's ground (common/plant/src/ode_ground.hpp): ODE's collider finds the terrain
// where terrain.yaml puts it, with its normal; the height field's axes and rows are ODE's own
// convention, so this is checked against Terrain::height, not assumed.
#include "ode_ground.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pivot {
namespace {

struct World {
  World() {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    space = dSimpleSpaceCreate(nullptr);
    ball = dCreateSphere(space, kRadius);
  }
  ~World() { dSpaceDestroy(space); }
  static constexpr double kRadius = 0.02;
  dSpaceID space;
  dGeomID ball;
};

Terrain sloped_rough_steps() {
  Terrain t;
  t.slopes.push_back(TerrainSlope{0.5, 4.0, 8 * M_PI / 180});
  t.steps.push_back(TerrainStep{5.0, 0.05});
  t.rough.push_back(TerrainRough{6.0, 9.0, 0.01, 0.5, 2});
  t.x_min = -1, t.x_max = 10, t.y_min = -1.5, t.y_max = 1.0;  // not symmetric in y: a flipped row order shows
  t.resolution = 0.01;
  return t;
}

TEST(OdeGround, ABallResting1mmIntoTheTerrainTouchesItThere) {
  World w;
  const Terrain t = sloped_rough_steps();
  const OdeGround ground(t, w.space);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const double x = -0.8 + 9.6 * ((k * 37) % 200) / 200.0, y = -1.3 + 2.1 * ((k * 53) % 200) / 200.0;
    if (std::abs(x - 5.0) < 0.05) continue;  // the step's edge: the ball meets its corner
    const double h = t.height(x, y);
    // The surface's normal from the slope's angle (the relief's is within 0.2 rad of it).
    dGeomSetPosition(w.ball, x, y, h + World::kRadius - 0.001);
    const std::optional<dContactGeom> c = ground.contact(w.ball);
    ASSERT_TRUE(c) << "no contact at " << x << ", " << y;
    EXPECT_NEAR(c->depth, 0.001 * (x > 0.5 && x < 4 ? std::cos(8 * M_PI / 180) : 1.0), 3e-4) << x << ", " << y;
    EXPECT_GT(c->normal[2], 0.9);
    if (x > 1 && x < 3.9) {
      EXPECT_NEAR(std::atan2(-c->normal[0], c->normal[2]), 8 * M_PI / 180, 0.01) << x;  // uphill: the normal leans back
    }
    dGeomSetPosition(w.ball, x, y, h + World::kRadius + 0.002);
    EXPECT_FALSE(ground.contact(w.ball)) << "contact 2 mm above the ground at " << x << ", " << y;
    ++checked;
  }
  EXPECT_GT(checked, 180);
}

TEST(OdeGround, FlatTerrainIsThePlaneEverywhere) {
  World w;
  const OdeGround ground(Terrain{}, w.space);
  dGeomSetPosition(w.ball, 1234.5, -77.0, World::kRadius - 0.001);
  const std::optional<dContactGeom> c = ground.contact(w.ball);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->depth, 0.001, 1e-9);
  EXPECT_NEAR(c->normal[2], 1.0, 1e-12);
}

TEST(OdeGround, BeyondTheExtentThereIsNoGround) {
  World w;
  const OdeGround ground(sloped_rough_steps(), w.space);
  dGeomSetPosition(w.ball, 11.0, 0, World::kRadius - 0.001);
  EXPECT_FALSE(ground.contact(w.ball));
}

}  // namespace
}  // namespace pivot
