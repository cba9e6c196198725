#pragma once
// Robustness trials in the one-process wiring (pivot robustness, docs/results.md): a push on a
// walking robot, or a plant whose parameters differ from the controller's, and whether the walk
// survives it; the largest survivable magnitude by bisection.
#include <functional>
#include <string>
#include <vector>

#include "pivot/model/robot_scaling.hpp"
#include "pivot/sim/scheduled_push.hpp"
#include "pivot/sim/walking_simulation.hpp"

namespace pivot {

// What every trial needs: the controller's model, its configuration, the physics, the start.
struct TrialSetup {
  RobotParameters robot;  // the controller's (robot.yaml)
  PlantConfig plant;
  ControllerConfig controller;
  Leg stance = Leg::Right;
  CanonicalState start;  // the post-impact state the walk starts from
  CommandDelay delay;    // answers this many ticks late (pivot sim --delay-ms; 0: the exact loop)
};

// What counts as recovered. Always: the steps are walked with no fall, each within max_step_s
// (a stalled walk is not recovered). The simulated pivot is a pin that holds whatever the
// force; with friction_cone the pivot force must also stay a real point foot's: F_n > 0 and
// |F_t|/F_n <= the plant's friction coefficient on every tick from the push (or the start)
// on, impact ticks left out (RunStatistics' contact figures).
struct Recovery {
  unsigned steps = 10;
  double max_step_s = 2.0;
  bool friction_cone = false;
};

struct TrialOutcome {
  bool recovered = false;
  unsigned steps = 0;             // steps walked in all
  std::string reason;             // why not recovered: the fall, a step that never came, the contact
  double min_normal_force = 0;    // [N], from the push (or the start) on
  double max_friction_ratio = 0;  // |F_t|/F_n
};

// Walks to the push, pushes, then requires `recovery.steps` more steps.
TrialOutcome push_trial(const TrialSetup& s, const PushSpec& push, const Recovery& recovery);

// A plant with `scales` applied while the controller keeps s.robot: `recovery.steps` steps.
TrialOutcome model_error_trial(const TrialSetup& s, const std::vector<RobotScale>& scales, const Recovery& recovery);

// The largest x in [0, x_max] with passes(x), assuming passes holds below a threshold and fails
// above it: from `first`, doubled until a failure (or x_max), then bisected until the bracket
// is narrower than `tolerance`. `trials` counts the calls. passes(0) is not called.
struct Bisection {
  double largest_passing = 0;   // the bracket's lower end (0 if `first` already fails and so on down)
  double smallest_failing = 0;  // its upper end; x_max if nothing failed
  bool reached_max = false;     // passes(x_max): the true limit is beyond the range searched
  int trials = 0;
};
Bisection bisect_largest_passing(const std::function<bool(double)>& passes, double first, double x_max, double tolerance);

}  // namespace pivot
