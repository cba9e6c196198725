#pragma once
// Robustness trials in the one-process wiring (pivot robustness, docs/results.md): a push on a
// walking robot, or a plant whose parameters differ from the controller's, and whether the walk
// survives it; the largest magnitude below which every magnitude tried is survived.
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

// The largest x in [0, x_max] below which passes(x) held at every point tried: passes at grid,
// 2 grid, 3 grid, ... until the first failure (or x_max), then bisection between the last passing
// point and that failure until the bracket is narrower than `tolerance`. The recovered set need not
// be an interval (a push of 23 N s can fall where 24-27 walk), so a search that doubles and bisects
// could step over a failure and report a limit above it; this one cannot, for a failing window at
// least `grid` wide. A narrower window between two grid points is not seen. `trials` counts the
// calls; passes(0) is not called.
struct Bisection {
  double largest_passing = 0;   // the bracket's lower end (0 if the first grid point fails and so on down)
  double smallest_failing = 0;  // its upper end; x_max if nothing failed
  bool reached_max = false;     // passes at every grid point up to x_max: the true limit is beyond the range
  double grid = 0;              // the spacing of the points tried before the bisection
  int trials = 0;
};
Bisection scan_largest_passing(const std::function<bool(double)>& passes, double grid, double x_max, double tolerance);

}  // namespace pivot
