// Blind walking (docs/terrain.md): the blind configuration (blind.yaml: the default with late
// touchdown and the QP's friction at 0.3) on the ODE plant's frictional ground
// over the test grounds of deploy/config/terrain/, never told the terrain. Each walk is 100 steps
// from the `walking` initial state; the figures are printed for docs/results.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/plant/plant_config_loader.hpp"
#include "pivot/sim/run_statistics.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {

struct TerrainWalk {
  unsigned steps = 0;
  bool fallen = false;
  std::string fall_reason;
  double x = 0, z = 0;  // where the stance foot ended, world [m]
  double slip = 0, max_ratio = 0;
};

TerrainWalk walk(const std::string& terrain, unsigned steps) {
  PlantConfig plant;
  plant.contact = ContactModel::Frictional;
  set_terrain_file(plant, resolve_config(terrain));
  const ControllerConfig cc = load_controller_config(resolve_config("blind.yaml"));
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), plant, cc);
  RunStatistics stats(cc.gait, plant.friction_coefficient);
  sim.on_tick = [&](const TickRecord& r) { stats.add_tick(r); };
  sim.reset(start.stance, start.state);
  while (sim.plant().step_index() < steps && !sim.plant().fallen() && sim.plant().time() < 2.0 * steps) sim.tick();
  TerrainWalk w;
  w.steps = sim.plant().step_index();
  w.fallen = sim.plant().fallen();
  w.fall_reason = sim.plant().fall_reason();
  w.x = sim.plant().frame().origin.x();
  w.z = sim.plant().frame().origin.z();
  w.slip = stats.slip_distance();
  w.max_ratio = stats.max_friction_ratio();
  std::printf("[ measured ] %s: %u steps, stance foot at x %.2f m, z %.3f m, slip %.3f m, max |F_t|/F_n %.3f%s%s\n", terrain.c_str(),
              w.steps, w.x, w.z, w.slip, w.max_ratio, w.fallen ? ", fell: " : "", w.fall_reason.c_str());
  return w;
}

}  // namespace

TEST(TerrainWalk, StepsDownOf5cmUnknownToTheController) {
  const TerrainWalk w = walk("terrain/steps_down_5cm.yaml", 100);
  EXPECT_FALSE(w.fallen) << w.fall_reason;
  EXPECT_EQ(w.steps, 100u);
  EXPECT_GT(w.x, 35.5) << "past the twentieth step down (x = 39.5 m: the walk's 40 m)";
  EXPECT_LT(w.z, -0.85 + 0.02) << "the stance foot went down the steps: at least 17 of them";
}

TEST(TerrainWalk, RoughGroundWithin2cm) {
  const TerrainWalk w = walk("terrain/rough_2cm.yaml", 100);
  EXPECT_FALSE(w.fallen) << w.fall_reason;
  EXPECT_EQ(w.steps, 100u);
}

TEST(TerrainWalk, FrictionPatchesFromMu03To1) {
  const TerrainWalk w = walk("terrain/friction_patches.yaml", 100);
  EXPECT_FALSE(w.fallen) << w.fall_reason;
  EXPECT_EQ(w.steps, 100u);
  EXPECT_GT(w.x, 33.5) << "across all the patches";
  EXPECT_GT(w.max_ratio, 0.7) << "the mu 1.0 patches carried more than the plant's 0.7";
}
