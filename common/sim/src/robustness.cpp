#include "pivot/sim/robustness.hpp"

#include <algorithm>
#include <cmath>

#include "pivot/sim/run_statistics.hpp"
#include "pivot/sim/scheduled_push.hpp"

namespace pivot {
namespace {

// Steps the simulation to the next impact; false (with the reason) on a fall or a stall.
bool next_step(WalkingSimulation& sim, double max_step_s, TrialOutcome& out) {
  const double t_end = sim.plant().time() + max_step_s;
  while (sim.plant().time() < t_end) {
    const StepEvents ev = sim.tick();
    if (ev.fell) {
      out.reason = sim.plant().fall_reason();
      return false;
    }
    if (ev.impact) {
      ++out.steps;
      return true;
    }
  }
  out.reason = "no impact within " + std::to_string(max_step_s) + " s";
  return false;
}

// The contact verdict once the steps are walked.
void finish(const RunStatistics& stats, const Recovery& recovery, double mu, TrialOutcome& out) {
  out.min_normal_force = stats.min_normal_force();
  out.max_friction_ratio = stats.max_friction_ratio();
  out.recovered = true;
  if (recovery.friction_cone && (out.min_normal_force <= 0 || out.max_friction_ratio > mu * (1 + kCoulombTolerance))) {
    out.recovered = false;
    out.reason = out.min_normal_force <= 0 ? "the ground pulled on the pivot (F_n < 0)" : "the pivot force left the friction cone";
  }
}

}  // namespace

TrialOutcome push_trial(const TrialSetup& s, const PushSpec& push, const Recovery& recovery) {
  const BipedModel model(s.robot);
  WalkingSimulation sim(model, s.plant, s.controller);
  if (s.delay.ticks > 0) sim.set_command_delay(s.delay);
  sim.reset(s.stance, s.start);
  TrialOutcome out;
  ScheduledPush scheduled(push, s.plant.dt());
  scheduled.poll(sim.plant(), false);
  double last_impact = 0;
  while (!scheduled.pushed()) {
    const StepEvents ev = sim.tick();
    if (ev.fell) {
      out.reason = sim.plant().fall_reason();
      return out;
    }
    if (ev.impact) {
      ++out.steps;  // a phase close to 1 may meet the next impact first
      last_impact = sim.plant().time();
    } else if (sim.plant().time() - last_impact > recovery.max_step_s) {
      out.reason = "no impact within " + std::to_string(recovery.max_step_s) + " s";
      return out;
    }
    scheduled.poll(sim.plant(), ev.impact);
  }
  RunStatistics stats(s.controller.gait, s.plant.friction_coefficient);
  stats.set_contact(contact_model_name(s.plant.contact));
  sim.on_tick = [&](const TickRecord& r) { stats.add_tick(r); };
  const unsigned goal = push.step + recovery.steps;
  while (out.steps < goal)
    if (!next_step(sim, recovery.max_step_s, out)) return out;
  finish(stats, recovery, s.plant.friction_coefficient, out);
  return out;
}

TrialOutcome model_error_trial(const TrialSetup& s, const std::vector<RobotScale>& scales, const Recovery& recovery) {
  const BipedModel model(s.robot), plant_model(scaled(s.robot, scales));
  WalkingSimulation sim(model, plant_model, s.plant, s.controller);
  if (s.delay.ticks > 0) sim.set_command_delay(s.delay);
  RunStatistics stats(s.controller.gait, s.plant.friction_coefficient);
  stats.set_contact(contact_model_name(s.plant.contact));
  sim.on_tick = [&](const TickRecord& r) { stats.add_tick(r); };
  sim.reset(s.stance, s.start);
  TrialOutcome out;
  while (out.steps < recovery.steps)
    if (!next_step(sim, recovery.max_step_s, out)) return out;
  finish(stats, recovery, s.plant.friction_coefficient, out);
  return out;
}

Bisection scan_largest_passing(const std::function<bool(double)>& passes, double grid, double x_max, double tolerance) {
  Bisection b;
  b.grid = grid;
  double lo = 0, hi = x_max;
  for (int k = 1;; ++k) {  // the grid, up to the first failure
    const double x = std::min(k * grid, x_max);
    ++b.trials;
    if (!passes(x)) {
      hi = x;
      break;
    }
    lo = x;
    if (x >= x_max) {
      b.reached_max = true;
      break;
    }
  }
  while (!b.reached_max && hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    ++b.trials;
    (passes(mid) ? lo : hi) = mid;
  }
  b.largest_passing = lo;
  b.smallest_failing = hi;
  return b;
}

}  // namespace pivot
