// ALIP foot placement (common/controller gait_planner_impl.hpp alip_impact, AlipFootstep): its
// symmetric orbit is a fixed point, the step lasts step_time on the step's clock, the placement
// makes the LIP reach the orbit's momentum one step later, and its derivatives (the planner is
// differentiated for exact Lie derivatives) match finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/controller/gait_planner.hpp"

namespace pivot {
namespace {

constexpr double kG = 9.81;

GaitParameters alip(double step_time = 0.4) {
  GaitParameters g;
  g.alip.enabled = true;
  g.alip.step_time = step_time;
  return g;
}

// The symmetric ALIP orbit of step time T: l_y = Ly_minus at both ends, x_c+ = -x_c-; laterally
// y_c+ = yc_d with l_x+ = kappa yc_d.
struct Orbit {
  double x_plus, ly, y_plus, lx_plus;
};
Orbit symmetric_orbit(const GaitParameters& g, double T) {
  const double l = std::sqrt(kG / g.z0), zl = g.z0 * l, th = std::tanh(0.5 * l * T);
  return {-g.Ly_minus * th / zl, g.Ly_minus, g.yc_d, zl * th * g.yc_d};
}

// The state t after the start of a step that began on the orbit at time t0, on the LIP.
PlannerState on_orbit(const GaitParameters& g, double T, double t0, double t) {
  const Lip lip{g.z0, kG};
  const Orbit o = symmetric_orbit(g, T);
  const SagittalLip sag = SagittalLip::from(lip, o.x_plus, o.ly);
  const LateralLip lat = LateralLip::from(lip, o.y_plus, o.lx_plus);
  PlannerState s{sag.x(lip, t), lat.y(lip, t), lat.lx(lip, t), sag.ly(lip, t)};
  s.t = t0 + t;
  return s;
}

StepStart start_at(const GaitParameters& g, double T, double t0) {
  return {.xc_plus = symmetric_orbit(g, T).x_plus, .xs_plus = -0.39, .ys_plus = 0.21, .t_start = t0};
}

TEST(AlipFootstep, ItsSymmetricOrbitIsAFixedPoint) {
  const double T = 0.4, t0 = 12.5;
  const GaitParameters g = alip(T);
  const Orbit o = symmetric_orbit(g, T);
  for (double t : {0.0, 0.1, 0.3}) {
    const GaitPlan p = plan_step(g, kG, start_at(g, T, t0), on_orbit(g, T, t0, t));
    EXPECT_TRUE(p.valid) << p.reason;
    EXPECT_NEAR(p.T, T - t, 1e-9) << "the step ends step_time after its start, on the samples' clock";
    EXPECT_NEAR(p.xL_minus, -o.x_plus, 1e-9) << "x_c- = -x_c+ on the symmetric orbit";
    EXPECT_NEAR(p.xs_target, -2 * o.x_plus, 1e-9) << "the next x_c+ is this step's: [PA eq. 20] with x_c+ for x*";
    EXPECT_NEAR(p.zc_dot_target, 0, 1e-12) << "the impact keeps the momentum";
    EXPECT_NEAR(p.yL_minus, g.yc_d, 1e-9);
    EXPECT_NEAR(p.yc_star, g.yc_d, 1e-9) << "the lateral orbit's y_c+ again";
    EXPECT_NEAR(p.ys_target, 2 * g.yc_d, 1e-9);
  }
}

TEST(AlipFootstep, TheDefaultStepTimeIsTheNominalOrbits) {
  GaitParameters g = alip(0);
  const Lip lip{g.z0, kG};
  const double xn = x_at_momentum<double>(lip, g.x_star, g.Ly_star, g.Ly_minus);
  const double Tn = time_to_impact<double>(lip, g.x_star, g.Ly_star, xn, g.Ly_minus);
  PlannerState s{g.x_star, 0.1, 0.2, g.Ly_star};
  s.t = 3.0;
  EXPECT_NEAR(plan_step(g, kG, StepStart{.xc_plus = g.x_star, .xs_plus = -0.39, .ys_plus = 0.21, .t_start = 3.0}, s).T, Tn, 1e-9);
  EXPECT_NEAR(Tn, 0.463, 1e-3);
}

TEST(AlipFootstep, ThePlacementReachesTheOrbitsMomentumOneStepLater) {
  // Pushed forward and back mid-step: the predicted l_y- is the LIP's from now, the next x_c+ is
  // where the LIP from (x_c+, l_y-) has Ly_minus after step_time (one-step-ahead prediction).
  const double T = 0.4;
  const GaitParameters g = alip(T);
  const Lip lip{g.z0, kG};
  for (double dly : {-0.1, 0.1, 0.2}) {
    PlannerState s = on_orbit(g, T, 0, 0.15);
    s.ly += dly;
    const GaitPlan p = plan_step(g, kG, start_at(g, T, 0), s);
    const SagittalLip now = SagittalLip::from(lip, s.xc, s.ly);
    EXPECT_NEAR(p.xL_minus, now.x(lip, 0.25), 1e-9);
    const double ly_minus = now.ly(lip, 0.25);
    const double xc_plus = p.xL_minus - p.xs_target;
    EXPECT_EQ(dly > 0, xc_plus < symmetric_orbit(g, T).x_plus) << "more momentum, a longer step";
    EXPECT_NEAR(SagittalLip::from(lip, xc_plus, ly_minus).ly(lip, T), g.Ly_minus, 1e-9) << dly;
  }
  // Laterally: pushed outward, the next y_c+ is where the LIP from it and l_x+ = -l_x- reaches
  // the orbit's end-of-step l_x.
  PlannerState s = on_orbit(g, T, 0, 0.15);
  s.lx -= 0.05;
  const GaitPlan p = plan_step(g, kG, start_at(g, T, 0), s);
  const double lx_minus = LateralLip::from(lip, s.yc, s.lx).lx(lip, 0.25);
  EXPECT_NEAR(p.lx_minus, lx_minus, 1e-9);
  const Orbit o = symmetric_orbit(g, T);
  EXPECT_NEAR(LateralLip::from(lip, p.yc_star, -lx_minus).lx(lip, T), -o.lx_plus, 1e-9);
  EXPECT_GT(p.ys_target, 2 * g.yc_d) << "pushed outward, a wider step";
}

TEST(AlipFootstep, PastItsTimeTheSwingGoesDownAndThePlacementIsBounded) {
  const double T = 0.4;
  const GaitParameters g = alip(T);
  PlannerState s = on_orbit(g, T, 0, 0.45);
  const GaitPlan p = plan_step(g, kG, start_at(g, T, 0), s);
  EXPECT_DOUBLE_EQ(p.T, 0);
  EXPECT_NEAR(p.x_end, s.xc - g.alip.due_overshoot, 1e-12) << "z_s^d ends behind x_c: below the ground now";
  PlannerState fast = on_orbit(g, T, 0, 0.1);
  fast.ly += 1.0;
  fast.lx -= 0.6;
  const GaitPlan q = plan_step(g, kG, start_at(g, T, 0), fast);
  EXPECT_NEAR(q.xL_minus - q.xs_target, g.alip.xc_plus_min, 1e-12) << "x_c+ within its range";
  EXPECT_NEAR(q.ys_target, g.alip.step_width_max, 1e-12) << "y_s- within its bound";
}

TEST(AlipFootstep, WithTheTimingWindowAStepPushedForwardEndsEarly) {
  const double T = 0.4;
  GaitParameters g = alip(T);
  g.alip.impact_window = 0.03;
  const Lip lip{g.z0, kG};
  const Orbit o = symmetric_orbit(g, T);
  // On the orbit the window changes nothing.
  const GaitPlan on = plan_step(g, kG, start_at(g, T, 0), on_orbit(g, T, 0, 0.1));
  EXPECT_NEAR(on.T, T - 0.1, 1e-9);
  EXPECT_NEAR(on.xL_minus, -o.x_plus, 1e-9);
  // Pushed forward: without the window x_c- runs past it; with it the impact comes where x_c is
  // the window past the orbit's x_c-, sooner, and the placement is the one-step-ahead one there.
  PlannerState s = on_orbit(g, T, 0, 0.1);
  s.ly += 0.3;
  const GaitPlan fixed = plan_step(alip(T), kG, start_at(g, T, 0), s);
  const GaitPlan early = plan_step(g, kG, start_at(g, T, 0), s);
  EXPECT_GT(fixed.xL_minus, -o.x_plus + 0.03);
  EXPECT_NEAR(early.xL_minus, -o.x_plus + 0.03, 1e-9);
  EXPECT_LT(early.T, fixed.T);
  const SagittalLip now = SagittalLip::from(lip, s.xc, s.ly);
  EXPECT_NEAR(now.x(lip, early.T), early.xL_minus, 1e-9) << "the LIP's time to that x_c";
  const double xc_plus = early.xL_minus - early.xs_target;
  EXPECT_NEAR(SagittalLip::from(lip, xc_plus, now.ly(lip, early.T)).ly(lip, T), g.Ly_minus, 1e-9);
  // Past that x_c already: due now, the swing ends behind x_c.
  PlannerState past = s;
  past.xc = -o.x_plus + 0.05;
  const GaitPlan due = plan_step(g, kG, start_at(g, T, 0), past);
  EXPECT_DOUBLE_EQ(due.T, 0);
  EXPECT_NEAR(due.x_end, past.xc - g.alip.due_overshoot, 1e-12);
}

TEST(AlipFootstep, ThePlanHasTheDerivativesOfItsFiniteDifferences) {
  using AD = Eigen::AutoDiffScalar<Eigen::Vector4d>;
  const double T = 0.4;
  const GaitParameters g = alip(T);
  const StepStart start = start_at(g, T, 0);
  PlannerState pushed = on_orbit(g, T, 0, 0.12);
  pushed.ly += 0.1;
  pushed.lx -= 0.03;
  GaitParameters windowed = g;
  windowed.alip.impact_window = 0.03;
  PlannerState fast = on_orbit(g, T, 0, 0.1);
  fast.ly += 0.3;
  for (const auto& [gp, s0] : {std::pair{g, on_orbit(g, T, 0, 0.2)}, std::pair{g, pushed}, std::pair{windowed, fast}}) {
    PlannerStateT<AD> s;
    const double v[4] = {s0.xc, s0.yc, s0.lx, s0.ly};
    AD* f[4] = {&s.xc, &s.yc, &s.lx, &s.ly};
    for (int i = 0; i < 4; ++i) *f[i] = AD(v[i], 4, i);
    s.t = s0.t;
    const GaitPlanT<AD> p = plan_step<AD>(gp, kG, start, s);
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      double vp[4] = {v[0], v[1], v[2], v[3]}, vm[4] = {v[0], v[1], v[2], v[3]};
      vp[i] += h;
      vm[i] -= h;
      PlannerState sp{vp[0], vp[1], vp[2], vp[3]}, sm{vm[0], vm[1], vm[2], vm[3]};
      sp.t = sm.t = s0.t;
      const GaitPlan a = plan_step(gp, kG, start, sp), b = plan_step(gp, kG, start, sm);
      EXPECT_NEAR(p.xL_minus.derivatives()(i), (a.xL_minus - b.xL_minus) / (2 * h), 1e-5) << i;
      EXPECT_NEAR(p.xs_target.derivatives()(i), (a.xs_target - b.xs_target) / (2 * h), 1e-5) << i;
      EXPECT_NEAR(p.ys_target.derivatives()(i), (a.ys_target - b.ys_target) / (2 * h), 1e-5) << i;
      EXPECT_NEAR(p.zs_d.k[0].derivatives()(i), (a.zs_d.k[0] - b.zs_d.k[0]) / (2 * h), 1e-3) << i;
    }
  }
}

TEST(AlipFootstep, ItsSettingsAreReadFromTheControllerFileAndCheckedByName) {
  const GaitParameters g = load_gait_parameters(YamlReader::from_string(
      "alip_footstep: {enabled: true, step_time: 0.42, xc_plus_min: -0.3, xc_plus_max: -0.05, step_width_max: 0.3,\n"
      "                due_overshoot: 0.01, impact_window: 0.04}\n",
      "test"));
  EXPECT_TRUE(g.alip.enabled);
  EXPECT_DOUBLE_EQ(g.alip.step_time, 0.42);
  EXPECT_DOUBLE_EQ(g.alip.xc_plus_min, -0.3);
  EXPECT_DOUBLE_EQ(g.alip.xc_plus_max, -0.05);
  EXPECT_DOUBLE_EQ(g.alip.step_width_max, 0.3);
  EXPECT_DOUBLE_EQ(g.alip.due_overshoot, 0.01);
  EXPECT_DOUBLE_EQ(g.alip.impact_window, 0.04);
  EXPECT_FALSE(load_gait_parameters(YamlReader::from_string("z0: 0.7\n", "test")).alip.enabled) << "off unless asked";
  const auto refused = [](const char* yaml, const char* name) {
    try {
      load_gait_parameters(YamlReader::from_string(yaml, "test"));
      ADD_FAILURE() << name << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  refused("alip_footstep: {enable: true}\n", "enable");
  refused("alip_footstep: {enabled: true, step_time: 0.05}\n", "alip_footstep.step_time");
  refused("alip_footstep: {enabled: true, xc_plus_max: 0.1}\n", "alip_footstep.xc_plus_max");
  refused("alip_footstep: {enabled: true, impact_window: -0.1}\n", "alip_footstep.impact_window");
  refused("alip_footstep: {enabled: true}\nstep_adaptation: {enabled: true}\n", "two step planners");
}

}  // namespace
}  // namespace pivot
