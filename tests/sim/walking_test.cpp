// Walking on the ODE plant's pinned pivot (the paper's model) with the mechanics-based
// controller (one-process wiring): 100 steps
// from the nominal initial state within all limits, and convergence onto the same orbit from
// five seeded perturbed initial states.
#include <gtest/gtest.h>

#include <cstdio>

#include "pivot/plant/ode_plant.hpp"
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

Walk walk(const CanonicalState& start, unsigned steps, const ControllerConfig& ctl) {
  const PlantConfig plant = test::pinned_plant_physics();  // the paper's pivot (docs/robot.md)
  WalkingSimulation sim(robot(), plant, ctl);
  RunStatistics stats(ctl.gait, plant.friction_coefficient);
  sim.on_tick = [&](const TickRecord& r) { stats.add_tick(r); };
  sim.reset(Leg::Right, start);
  while (!sim.plant().fallen() && sim.plant().step_index() < steps)
    if (sim.tick().impact) stats.add_impact(sim.plant(), robot());
  return {stats.steps(),          sim.plant().fallen(),     sim.plant().fall_reason(),
          stats.max_abs_torque(), stats.min_normal_force(), stats.max_friction_ratio()};
}

Walk walk(const CanonicalState& start, unsigned steps) {
  return walk(start, steps, load_controller_config(resolve_config("controller.yaml")));
}

const CanonicalState& nominal_start() {
  static const CanonicalState s = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking").state;
  return s;
}

Eigen::Vector4d post_impact(const StepRecord& s) { return {s.xc, s.yc, s.lx, s.ly}; }

const Walk& nominal_walk() {
  static const Walk w = walk(nominal_start(), 100);
  return w;
}

}  // namespace

TEST(Walking, HundredStepsFromTheNominalStateWithinAllLimits) {
  const Walk& w = nominal_walk();
  ASSERT_FALSE(w.fallen) << w.reason << " after " << w.steps.size() << " steps";
  ASSERT_EQ(w.steps.size(), 100u);
  const GaitParameters g;
  EXPECT_LE(w.max_u, g.u_max + 1e-9);
  EXPECT_GT(w.min_fn, 0.0) << "the ground pulled on the stance foot";
  EXPECT_LT(w.max_ratio, 0.7) << "beyond the friction coefficient";
  // Converged: the post-impact state repeats (every step, or every other step for a period-2
  // orbit) and sits on the commanded x* and L_y*.
  double drift = 0;
  for (std::size_t k = w.steps.size() - 20; k < w.steps.size(); ++k)
    drift = std::max(drift, (post_impact(w.steps[k]) - post_impact(w.steps[k - 2])).cwiseAbs().maxCoeff());
  EXPECT_LT(drift, 1e-3);
  const StepRecord& last = w.steps.back();
  EXPECT_NEAR(last.xc, g.x_star, 2e-3);
  EXPECT_NEAR(last.ly, g.Ly_star, 0.02 * g.Ly_star);
  std::printf(
      "[ measured ] 100 steps: max|u| %.1f N m, min F_n %.1f N, max |F_t|/F_n %.3f, post-impact drift %.2e, "
      "x_c+ %.4f, L_y+/m %.4f, y_c+ %.4f, L_x+/m %.4f\n",
      w.max_u, w.min_fn, w.max_ratio, drift, last.xc, last.ly, last.yc, last.lx);
}

TEST(Walking, PerturbedStartsConvergeOntoTheSameOrbit) {
  const Walk& ref = nominal_walk();
  ASSERT_GE(ref.steps.size(), 2u);
  const Eigen::Vector4d a = post_impact(ref.steps[ref.steps.size() - 1]), b = post_impact(ref.steps[ref.steps.size() - 2]);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    const CanonicalState start = perturbed_state(nominal_start(), rng);
    const Walk w = walk(start, 40);
    ASSERT_FALSE(w.fallen) << "seed " << seed << ": " << w.reason << " after " << w.steps.size() << " steps";
    const Eigen::Vector4d x = post_impact(w.steps.back());
    const double d = std::min((x - a).cwiseAbs().maxCoeff(), (x - b).cwiseAbs().maxCoeff());
    EXPECT_LT(d, 5e-3) << "seed " << seed << " ends at " << x.transpose();
    EXPECT_LE(w.max_u, 250 + 1e-9);
    EXPECT_GT(w.min_fn, 0.0);
    EXPECT_LT(w.max_ratio, 0.7);
    std::printf("[ measured ] seed %u: distance to the orbit after 40 steps %.2e\n", seed, d);
  }
}

// deploy/config/paper.yaml: the paper's controller ([PA eq. 34] sign-corrected, bounds at every
// step of the horizon, exact Lie derivatives) reaches a periodic orbit on x* and L_y*.
TEST(Walking, ThePapersControllerReachesAPeriodicOrbit) {
  const ControllerConfig paper = load_controller_config(resolve_config("paper.yaml"));
  ASSERT_EQ(paper.gait.lateral_law, LateralLaw::Paper);
  const Walk w = walk(nominal_start(), 40, paper);
  ASSERT_FALSE(w.fallen) << w.reason << " after " << w.steps.size() << " steps";
  double drift = 0;
  for (std::size_t k = w.steps.size() - 10; k < w.steps.size(); ++k)
    drift = std::max(drift, (post_impact(w.steps[k]) - post_impact(w.steps[k - 2])).cwiseAbs().maxCoeff());
  EXPECT_LT(drift, 1e-3);
  const StepRecord& last = w.steps.back();
  EXPECT_NEAR(last.xc, paper.gait.x_star, 2e-3);
  EXPECT_NEAR(last.ly, paper.gait.Ly_star, 0.02 * paper.gait.Ly_star);
  EXPECT_LE(w.max_u, paper.gait.u_max + 1e-9);
  std::printf(
      "[ measured ] paper.yaml, 40 steps: y_c+ %.4f, L_x+/m %.4f, drift %.2e, max|u| %.1f N m, min F_n %.1f N, "
      "max |F_t|/F_n %.2f (no contact constraints in the paper's QP)\n",
      last.yc, last.lx, drift, w.max_u, w.min_fn, w.max_ratio);
}

// [PA eq. 34] as printed, y_c* = y_c^d - rho((L_x-)^2 - (L_x^d)^2), narrows the step when the
// lateral momentum grows: each step moves y_c+ further from the orbit until the robot falls.
TEST(Walking, ThePapersLateralLawAsPrintedDiverges) {
  ControllerConfig printed = load_controller_config(resolve_config("paper.yaml"));
  printed.gait.lateral_law = LateralLaw::PaperAsPrinted;
  const Walk w = walk(nominal_start(), 20, printed);
  EXPECT_TRUE(w.fallen) << "walked " << w.steps.size() << " steps";
  ASSERT_GE(w.steps.size(), 3u);
  // The sign-corrected law's orbit has y_c+ = 0.106 m; the printed one leaves it step by step.
  const double orbit_yc = 0.106;
  for (std::size_t k = 1; k < w.steps.size(); ++k)
    EXPECT_GT(std::abs(w.steps[k].yc - orbit_yc), std::abs(w.steps[k - 1].yc - orbit_yc) - 1e-3) << "step " << k;
  std::printf("[ measured ] [PA eq. 34] as printed: y_c+ per step");
  for (const StepRecord& s : w.steps) std::printf(" %.3f", s.yc);
  std::printf("; %s after %zu steps\n", w.reason.c_str(), w.steps.size());
}
