// The ALIP foot-placement baseline (deploy/config/alip_footstep.yaml, `--controller alip_footstep`)
// on plant.yaml's frictional ground, in the one-process wiring: 200 steps from the nominal state
// within all limits, each step lasting its step_time, and the five seeded perturbed starts walking
// 25 steps (their minimum normal force is printed: 0 N in two of them, a tick of unloading).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/sim/run_statistics.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {

struct Walk {
  std::vector<StepRecord> steps;
  bool fallen = false;
  std::string reason;
  double max_u = 0, min_fn = 0, max_ratio = 0;
};

const ControllerConfig& alip() {
  static const ControllerConfig c = load_controller_config(resolve_controller("alip_footstep"));
  return c;
}

Walk walk(const CanonicalState& start, unsigned steps) {
  const PlantConfig plant = test::plant_physics();  // frictional ground
  WalkingSimulation sim(robot(), plant, alip());
  RunStatistics stats(alip().gait, plant.friction_coefficient);
  sim.on_tick = [&](const TickRecord& r) { stats.add_tick(r); };
  sim.reset(Leg::Right, start);
  while (!sim.plant().fallen() && sim.plant().step_index() < steps && sim.plant().time() < 2.0 * steps)
    if (sim.tick().impact) stats.add_impact(sim.plant(), robot());
  return {stats.steps(),          sim.plant().fallen(),     sim.plant().fall_reason(),
          stats.max_abs_torque(), stats.min_normal_force(), stats.max_friction_ratio()};
}

const CanonicalState& nominal_start() {
  static const CanonicalState s = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking").state;
  return s;
}

}  // namespace

TEST(AlipWalk, TheControllerIsChosenByName) {
  EXPECT_TRUE(alip().gait.alip.enabled);
  EXPECT_FALSE(alip().gait.adaptation.enabled);
  EXPECT_FALSE(load_controller_config(resolve_controller("default")).gait.alip.enabled);
  EXPECT_EQ(resolve_controller("paper"), resolve_config("paper.yaml"));
  EXPECT_EQ(resolve_controller("controller.yaml"), resolve_config("controller.yaml"));
}

TEST(AlipWalk, TwoHundredStepsOnFrictionalGroundWithinAllLimits) {
  const Walk w = walk(nominal_start(), 200);
  ASSERT_FALSE(w.fallen) << w.reason << " after " << w.steps.size() << " steps";
  ASSERT_EQ(w.steps.size(), 200u);
  const double Ts = alip().gait.alip.step_time;
  double worst_period = 0;
  for (std::size_t k = 10; k < w.steps.size(); ++k) worst_period = std::max(worst_period, std::abs(w.steps[k].period - Ts));
  EXPECT_LT(worst_period, 0.005) << "each step lasts step_time (the swing lands within a few ticks of it)";
  EXPECT_LE(w.max_u, alip().gait.u_max + 1e-9);
  EXPECT_GT(w.min_fn, 0.0) << "the ground pulled on the stance foot";
  // Sliding is allowed on frictional ground; beyond the cone is not (the solver's tolerance aside).
  EXPECT_LT(w.max_ratio, test::plant_physics().friction_coefficient * (1 + 1e-4)) << "beyond the friction coefficient";
  const double length = (w.steps.back().pivot - w.steps[9].pivot).head<2>().norm() / (w.steps.size() - 10);
  std::printf(
      "[ measured ] alip_footstep, 200 steps: worst |period - %.3f| %.4f s, step %.3f m, max|u| %.1f N m, min F_n %.1f N, "
      "max |F_t|/F_n %.3f\n",
      Ts, worst_period, length, w.max_u, w.min_fn, w.max_ratio);
}

TEST(AlipWalk, PerturbedStartsWalk) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    const Walk w = walk(perturbed_state(nominal_start(), rng), 25);
    EXPECT_FALSE(w.fallen) << "seed " << seed << ": " << w.reason << " after " << w.steps.size() << " steps";
    EXPECT_LE(w.max_u, alip().gait.u_max + 1e-9);
    // Measured, not required: the baseline's stance foot unloads for a tick in some (docs/results.md).
    std::printf("[ measured ] alip_footstep, seed %u: 25 steps, min F_n %.1f N\n", seed, w.min_fn);
  }
}
