// Robustness trials and the bisection behind pivot robustness (pivot/sim/robustness.hpp).
#include <gtest/gtest.h>

#include "pivot/sim/robustness.hpp"
#include "test_support.hpp"

using namespace pivot;

namespace {
TrialSetup setup() {
  TrialSetup s;
  s.robot = test::robot().params();
  s.plant = load_plant_config(YamlReader::from_file(resolve_config("plant.yaml")).child("physics"));
  s.controller = load_controller_config(resolve_config("controller.yaml"));
  const auto w = load_initial_states(resolve_config("initial_states.yaml"), test::robot()).at("walking");
  s.stance = w.stance;
  s.start = w.state;
  return s;
}
}  // namespace

TEST(Bisection, BracketsTheThresholdWithinTheTolerance) {
  int calls = 0;
  const Bisection b = scan_largest_passing(
      [&](double x) {
        ++calls;
        return x <= 13.3;
      },
      1, 80, 0.25);
  EXPECT_LE(b.largest_passing, 13.3);
  EXPECT_GT(b.smallest_failing, 13.3);
  EXPECT_LE(b.smallest_failing - b.largest_passing, 0.25);
  EXPECT_FALSE(b.reached_max);
  EXPECT_DOUBLE_EQ(b.grid, 1);
  EXPECT_EQ(b.trials, calls);
  // 1, 2, ..., 14 (fails), then the bracket [13, 14] halves twice to 0.25.
  EXPECT_EQ(calls, 14 + 2);
}

TEST(Bisection, AFailureBelowPassingImpulsesIsTheLimitNotSteppedOver) {
  // Recovered below 22.2 and again from 23.5 to 27 (as the left push at phase 0 of 2026-12-24):
  // the limit is 22.2, not a value between 23.5 and 27 that doubling and bisecting can land on.
  const auto passes = [](double x) { return x < 22.2 || (x > 23.5 && x < 27); };
  const Bisection b = scan_largest_passing(passes, 1, 80, 0.1);
  EXPECT_LT(b.largest_passing, 22.2);
  EXPECT_GE(b.smallest_failing, 22.2);
  EXPECT_LE(b.smallest_failing - b.largest_passing, 0.1);
  EXPECT_GT(b.largest_passing, 22.0);
  // A failing window narrower than the grid, between two of its points, is not seen.
  const Bisection narrow = scan_largest_passing([](double x) { return x < 30 && !(x > 12.2 && x < 12.8); }, 1, 80, 0.1);
  EXPECT_GT(narrow.largest_passing, 29.8);
}

TEST(Bisection, SaysWhenTheWholeRangePassesOrTheFirstTrialFails) {
  const Bisection all = scan_largest_passing([](double) { return true; }, 5, 80, 0.5);
  EXPECT_TRUE(all.reached_max);
  EXPECT_DOUBLE_EQ(all.largest_passing, 80);
  EXPECT_EQ(all.trials, 16);  // 5, 10, ..., 80
  const Bisection none = scan_largest_passing([](double x) { return x < 0.2; }, 5, 80, 0.5);
  EXPECT_FALSE(none.reached_max);
  EXPECT_LT(none.largest_passing, 0.2 + 1e-12);
  EXPECT_LE(none.smallest_failing - none.largest_passing, 0.5);
}

TEST(RobustnessTrials, NoPushIsRecoveredAHugeOneIsNot) {
  const TrialSetup s = setup();
  PushSpec push;
  push.direction_rad = M_PI / 2;  // to the left
  push.phase = 0.25;
  const Recovery rec{6, 2.0, true};
  push.impulse_ns = 0;
  const TrialOutcome calm = push_trial(s, push, rec);
  EXPECT_TRUE(calm.recovered) << calm.reason;
  EXPECT_EQ(calm.steps, push.step + rec.steps);
  EXPECT_GT(calm.min_normal_force, 0);
  push.impulse_ns = 150;  // 2.2 m/s sideways on a 67.7 kg robot
  const TrialOutcome hard = push_trial(s, push, rec);
  EXPECT_FALSE(hard.recovered);
  EXPECT_FALSE(hard.reason.empty());
}

TEST(RobustnessTrials, AnExactPlantModelWalksAGrossErrorDoesNot) {
  const TrialSetup s = setup();
  const Recovery rec{8, 2.0, false};
  const TrialOutcome exact = model_error_trial(s, {}, rec);
  EXPECT_TRUE(exact.recovered) << exact.reason;
  EXPECT_EQ(exact.steps, 8u);
  // A gross error is not walked: a plant torso at 0.2 of the controller's mass (it falls in step 8
  // or 9, so 20 steps are asked of it).
  const TrialOutcome gross = model_error_trial(s, {{"torso_mass", 0.2}}, Recovery{20, 2.0, false});
  EXPECT_FALSE(gross.recovered);
}
