// Step adaptation from the momentum LIP (common/controller step_adaptation.hpp, plan_step): on the
// nominal orbit it changes nothing; off it, each of its rules case by case, and its derivatives
// (the planner is differentiated for exact Lie derivatives) against finite differences.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/controller/gait_planner.hpp"

namespace pivot {
namespace {

constexpr double kG = 9.81;

GaitParameters adaptive() {
  GaitParameters g;
  g.lateral_law = LateralLaw::Capture;
  g.adaptation.enabled = true;
  return g;
}

GaitParameters paper_trigger() {
  GaitParameters g = adaptive();
  g.adaptation.enabled = false;
  return g;
}

const StepStart kStart{-0.18, -0.39, 0.21};

// The state t after the step's start on the nominal orbit's LIP, lateral included.
PlannerState on_orbit(const GaitParameters& g, double t) {
  const Lip lip{g.z0, kG};
  const SagittalLip sag = SagittalLip::from(lip, g.x_star, g.Ly_star);
  const LateralLip lat = LateralLip::from(lip, 0.112, 0.226);  // the walked orbit's post-impact lateral state
  return {sag.x(lip, t), lat.y(lip, t), lat.lx(lip, t), sag.ly(lip, t)};
}

TEST(StepAdaptation, TheLipReachesTheTimeItWasAskedFor) {
  const Lip lip{0.7, kG};
  for (const double ly : {0.5, 0.7, 1.0}) {
    const SagittalLip sag = SagittalLip::from(lip, -0.18, ly);
    for (const double x : {-0.05, 0.1, 0.25}) {
      const double t = time_to_reach<double>(lip, sag, x);
      ASSERT_TRUE(std::isfinite(t)) << ly << " " << x;
      EXPECT_NEAR(sag.x(lip, t), x, 1e-12);
      EXPECT_GT(t, 0);
    }
  }
  // Too little momentum to pass over the pivot: x = 0.1 is never reached.
  EXPECT_TRUE(std::isnan(time_to_reach<double>(lip, SagittalLip::from(lip, -0.18, 0.3), 0.1)));
}

TEST(StepAdaptation, OnTheNominalOrbitThePlanIsThePapers) {
  const GaitParameters on = adaptive(), off = paper_trigger();
  for (const double t : {0.0, 0.1, 0.2, 0.3, 0.4}) {
    const PlannerState s = on_orbit(on, t);
    const GaitPlan a = plan_step(on, kG, kStart, s), b = plan_step(off, kG, kStart, s);
    EXPECT_NEAR(a.T, b.T, 1e-9) << t;
    EXPECT_NEAR(a.xL_minus, b.xL_minus, 1e-9) << t;
    EXPECT_NEAR(a.xs_target, b.xs_target, 1e-9) << t;
    EXPECT_NEAR(a.ys_target, b.ys_target, 1e-9) << t;
    EXPECT_NEAR(a.zc_dot_target, b.zc_dot_target, 1e-9) << t;
  }
}

TEST(StepAdaptation, PushedForwardTheImpactComesNoEarlierThanTheWindowAndLandsFurther) {
  const GaitParameters on = adaptive(), off = paper_trigger();
  const double xn = nominal_impact_x(on, Lip{on.z0, kG});
  // +0.08: the paper's trigger comes before the window; +0.6: L_y is past L_y- already (the
  // paper's plan falls back to its "cannot reach" guess), by more than z_c_dot- can take back.
  for (const double push : {0.08, 0.6}) {
    PlannerState s = on_orbit(on, 0.05);
    s.ly += push;
    const GaitPlan a = plan_step(on, kG, kStart, s), b = plan_step(off, kG, kStart, s);
    EXPECT_NEAR(a.xL_minus, xn - on.adaptation.impact_window, 1e-9) << push;
    EXPECT_GT(a.T, 0.05) << push;
    if (push < 0.1) {
      EXPECT_LT(b.xL_minus, xn - on.adaptation.impact_window) << "the paper's trigger comes early";
      EXPECT_NEAR(a.xs_target, a.xL_minus - on.x_star, 1e-9) << "z_c_dot- within its bounds: x_c+ = x*";
    } else {
      // z_c_dot- at its bound: x_c+ further behind the new foot than x*, a longer step.
      EXPECT_NEAR(a.zc_dot_target, on.adaptation.zc_dot_min, 1e-9);
      EXPECT_GT(a.xs_target, a.xL_minus - on.x_star + 0.01);
    }
    EXPECT_GE(a.zc_dot_target, on.adaptation.zc_dot_min) << push;
    EXPECT_LT(a.zc_dot_target, b.zc_dot_target) << "the momentum the impact will have, not L_y-: " << push;
  }
}

TEST(StepAdaptation, PushedBackTheImpactComesNoLaterThanTheWindow) {
  const GaitParameters on = adaptive(), off = paper_trigger();
  PlannerState s = on_orbit(on, 0.05);
  s.ly -= 0.1;
  s.lx = 0.17;  // and little lateral momentum, so only the window acts
  const GaitPlan a = plan_step(on, kG, kStart, s), b = plan_step(off, kG, kStart, s);
  const double xn = nominal_impact_x(on, Lip{on.z0, kG});
  EXPECT_GT(b.xL_minus, xn + on.adaptation.impact_window);
  EXPECT_NEAR(a.xL_minus, xn + on.adaptation.impact_window, 1e-9);
  EXPECT_LT(a.T, b.T);
  EXPECT_LT(a.xs_target, b.xs_target) << "a shorter step";
}

TEST(StepAdaptation, ALateralPushOutwardEndsTheStepAtTheWidthBound) {
  const GaitParameters on = adaptive(), off = paper_trigger();
  PlannerState s = on_orbit(on, 0.05);
  s.lx -= 0.12;  // pushed away from the stance foot (l_x = -z0 y_dot)
  const GaitPlan a = plan_step(on, kG, kStart, s), b = plan_step(off, kG, kStart, s);
  EXPECT_GT(b.ys_target, on.adaptation.step_width_max);
  EXPECT_NEAR(a.ys_target, on.adaptation.step_width_max, 1e-6);
  EXPECT_LT(a.T, b.T);
  EXPECT_TRUE(a.valid) << a.reason;
}

TEST(StepAdaptation, ACrossingStepPastTheCrossBoundEndsTheStepThere) {
  GaitParameters g = adaptive(), without = adaptive();
  g.adaptation.step_cross_max = 0.3;
  g.adaptation.min_step_advance = without.adaptation.min_step_advance = 0;  // the bound alone
  PlannerState s = on_orbit(g, 0.05);
  s.lx += 0.5;  // pushed hard toward and over the stance foot: the capture law crosses the legs
  const GaitPlan a = plan_step(g, kG, kStart, s), b = plan_step(without, kG, kStart, s);
  ASSERT_LT(b.ys_target, -0.3) << "without the bound, a crossing step past it";
  EXPECT_NEAR(a.ys_target, -0.3, 1e-6) << "with it, the step ends where the placement reaches it";
  EXPECT_LT(a.T, b.T);
  EXPECT_TRUE(a.valid) << a.reason;
  // A smaller crossing, and the orbit: unchanged.
  PlannerState small = on_orbit(g, 0.05);
  small.lx += 0.12;
  EXPECT_EQ(plan_step(g, kG, kStart, small).T, plan_step(without, kG, kStart, small).T);
  EXPECT_EQ(plan_step(g, kG, kStart, on_orbit(g, 0.1)).T, plan_step(without, kG, kStart, on_orbit(g, 0.1)).T);
}

TEST(StepAdaptation, AStepTheBoundEndsLandsOnTheBoundHoweverFarTheCaptureLawHasRun) {
  GaitParameters g = adaptive();
  g.adaptation.step_cross_max = 0.3;
  g.adaptation.min_step_advance = 0;
  g.adaptation.land_on_bound = true;
  const GaitParameters paper = paper_trigger();
  // Pushed so hard outward that the placement is past the bound already: due now, on the bound.
  PlannerState out = on_orbit(g, 0.2);
  out.lx -= 0.6;
  ASSERT_GT(plan_step(paper, kG, kStart, out).ys_target, g.adaptation.step_width_max + 0.1) << "the capture law runs on";
  const GaitPlan a = plan_step(g, kG, kStart, out);
  EXPECT_EQ(a.T, 0.0);
  EXPECT_NEAR(a.ys_target, g.adaptation.step_width_max, 1e-12);
  GaitParameters chasing = g;
  chasing.adaptation.land_on_bound = false;  // due now too, but the placement follows the capture law
  EXPECT_GT(plan_step(chasing, kG, kStart, out).ys_target, g.adaptation.step_width_max + 0.005);
  // And toward the stance foot, a crossing step past its bound: due now, on -step_cross_max.
  PlannerState in = on_orbit(g, 0.2);
  in.lx += 1.2;
  ASSERT_LT(plan_step(paper, kG, kStart, in).ys_target, -0.4);
  const GaitPlan c = plan_step(g, kG, kStart, in);
  EXPECT_EQ(c.T, 0.0);
  EXPECT_NEAR(c.ys_target, -0.3, 1e-12);
}

TEST(StepAdaptation, ADueStepTheBoundEndsTracksItsTargetsAsTheyMove) {
  GaitParameters g = adaptive();
  g.adaptation.min_step_advance = 0;
  g.adaptation.land_on_bound = true;
  g.adaptation.due_on_target = true;
  GaitParameters lines = g;
  lines.adaptation.due_on_target = false;
  PlannerState out = on_orbit(g, 0.2);
  out.lx -= 0.6;  // pushed so hard outward that the step is due now, on the width bound
  const GaitPlan a = plan_step(g, kG, kStart, out), b = plan_step(lines, kG, kStart, out);
  ASSERT_EQ(a.T, 0.0);
  ASSERT_EQ(b.T, 0.0);
  EXPECT_EQ(a.xs_target, b.xs_target) << "the same targets";
  EXPECT_EQ(a.ys_target, b.ys_target);
  // The lines end just behind x_c, and at x_c they ask for the line's slope, here more than
  // twice the target's own rate in x_c (x_s- = x_c - x_c+: 1).
  EXPECT_GT(b.xs_d.d1(out.xc), 2.0);
  // On target: x_s^d = x_c - x_c+, at the target now and moving with it; y_s^d at its target, flat.
  EXPECT_NEAR(a.xs_d.value(out.xc), a.xs_target, 1e-12);
  for (const double x : {out.xc - 0.05, out.xc, out.xc + 0.05}) {
    EXPECT_NEAR(a.xs_d.d1(x), 1.0, 1e-12);
    EXPECT_EQ(a.xs_d.d2(x), 0.0);
    EXPECT_DOUBLE_EQ(a.ys_d.value(x), a.ys_target);
    EXPECT_EQ(a.ys_d.d1(x), 0.0);
  }
  EXPECT_EQ(a.zs_d.value(out.xc), b.zs_d.value(out.xc)) << "z_s^d still goes below the ground";
  EXPECT_LT(a.zs_d.value(out.xc), 0.0);
  // A step that has come to the impact window's end (due too, not ended early) keeps its lines,
  // and so does the nominal orbit.
  PlannerState late = on_orbit(g, 0.6);
  ASSERT_EQ(plan_step(g, kG, kStart, late).T, 0.0);
  EXPECT_EQ(plan_step(g, kG, kStart, late).xs_d.d1(late.xc), plan_step(lines, kG, kStart, late).xs_d.d1(late.xc));
  for (const double t : {0.05, 0.2, 0.35})
    EXPECT_EQ(plan_step(g, kG, kStart, on_orbit(g, t)).xs_d.k[2], plan_step(lines, kG, kStart, on_orbit(g, t)).xs_d.k[2]);
}

TEST(StepAdaptation, ALateralPushInwardWaits) {
  const GaitParameters on = adaptive(), off = paper_trigger();
  PlannerState s = on_orbit(on, 0.05);
  s.lx += 0.12;
  const GaitPlan a = plan_step(on, kG, kStart, s), b = plan_step(off, kG, kStart, s);
  EXPECT_NEAR(a.T, b.T, 1e-9);
  EXPECT_NEAR(a.ys_target, b.ys_target, 1e-9);
}

TEST(StepAdaptation, ThePlacementPutsTheNextStepOnTheNominalEnergy) {
  const GaitParameters g = adaptive();
  const Lip lip{g.z0, kG};
  const double gz0 = kG * g.z0, energy = g.Ly_star * g.Ly_star - gz0 * g.x_star * g.x_star;
  for (const double ly : {1.3, 1.5, 1.7}) {
    const StepPlacement<double> p = place_step<double>(g, lip, 0.18, ly);
    EXPECT_DOUBLE_EQ(p.zc_dot, g.adaptation.zc_dot_min) << "the bound holds";
    const double ly_plus = ly + (0.18 - p.xc_plus) * p.zc_dot;  // [PA eq. 16]
    if (p.xc_plus > g.adaptation.xc_plus_min) {
      EXPECT_NEAR(ly_plus * ly_plus - gz0 * p.xc_plus * p.xc_plus, energy, 1e-6) << ly;
    }
    EXPECT_LT(p.xc_plus, g.x_star);
  }
  const StepPlacement<double> nominal = place_step<double>(g, lip, nominal_impact_x(g, lip), g.Ly_minus);
  EXPECT_NEAR(nominal.xc_plus, g.x_star, 1e-12);
}

TEST(StepAdaptation, AFootExpectedHigherHasItsMomentumLossInThePlacement) {
  // [PA eq. 16] with the next foot h higher: l_y+ = l_y- + z_c_dot- (x_c- - x_c+) - h l_y- / z0.
  const GaitParameters g = adaptive();
  const Lip lip{g.z0, kG};
  const double x = nominal_impact_x(g, lip);
  const StepPlacement<double> level = place_step<double>(g, lip, x, g.Ly_minus);
  const StepPlacement<double> zero = place_step<double>(g, lip, x, g.Ly_minus, 0.0);
  EXPECT_EQ(zero.zc_dot, level.zc_dot) << "level feet: the paper's, to the bit";
  EXPECT_EQ(zero.xc_plus, level.xc_plus);
  for (const double h : {0.03, -0.03, 0.06, -0.06}) {
    const StepPlacement<double> p = place_step<double>(g, lip, x, g.Ly_minus, h);
    ASSERT_GT(p.zc_dot, g.adaptation.zc_dot_min) << h;
    ASSERT_LT(p.zc_dot, g.adaptation.zc_dot_max) << h;
    EXPECT_NEAR(g.Ly_minus + p.zc_dot * (x - p.xc_plus) - h * g.Ly_minus / g.z0, g.Ly_star, 1e-12) << "l_y+ = L_y* about the higher foot";
    EXPECT_EQ(p.zc_dot > level.zc_dot, h > 0) << "up: the COM rises into the impact; down: it falls into it";
  }
  // In the plan: the rise expected is rise_gain times the last one, -zs_plus (the trailing foot's height).
  GaitParameters up = g;
  up.adaptation.rise_gain = 1.0;
  const PlannerState s = on_orbit(g, 0.05);
  StepStart after_step_up = kStart;
  after_step_up.zs_plus = -0.04;
  const GaitPlan flat = plan_step(g, kG, after_step_up, s), expected = plan_step(up, kG, after_step_up, s);
  const GaitPlan level_start = plan_step(up, kG, kStart, s);
  EXPECT_EQ(level_start.zc_dot_target, flat.zc_dot_target) << "a level start expects a level foot";
  EXPECT_GT(expected.zc_dot_target, flat.zc_dot_target + 0.03);
  EXPECT_EQ(load_gait_parameters(YamlReader::from_string("step_adaptation: {rise_gain: 1.0}\n", "test")).adaptation.rise_gain, 1.0);
  EXPECT_THROW(load_gait_parameters(YamlReader::from_string("step_adaptation: {rise_gain: 3.0}\n", "test")), std::exception);
}

TEST(StepAdaptation, PushedBackSoFarThatTheComTurnsBackTheStepIsTakenBehindIt) {
  GaitParameters g = adaptive();
  g.adaptation.catch_offset = 0.06;
  const GaitParameters without = adaptive();
  const double k = std::sqrt(kG * g.z0);
  PlannerState s = on_orbit(g, 0.05);
  s.ly = 0.2;  // l_y^2 < g z0 x_c^2 with x_c < 0: the LIP turns the COM back before the pivot
  ASSERT_LT(s.ly * s.ly, k * k * s.xc * s.xc);
  const GaitPlan a = plan_step(g, kG, kStart, s), b = plan_step(without, kG, kStart, s);
  EXPECT_TRUE(a.valid) << a.reason;
  EXPECT_EQ(a.T, 0) << "due now";
  EXPECT_NEAR(a.xs_target, s.xc - 0.06, 1e-12) << "the foot 6 cm behind the COM";
  EXPECT_LT(value_of(a.x_end), s.xc) << "the swing trajectories end behind x_c";
  EXPECT_LT(a.zs_d.value(s.xc), 0) << "so the foot goes down now";
  EXPECT_EQ(a.zc_dot_target, 0);
  EXPECT_GT(b.xs_target, 0) << "without it, the paper's impact ahead of the pivot, never reached";
  // A COM already moving back: the foot further behind, so it does not pass back over it.
  s.ly = -0.1;
  EXPECT_NEAR(plan_step(g, kG, kStart, s).xs_target, s.xc - 0.06 - 0.1 / k, 1e-12);
  // Not in the step's first catch_min_advance: the momenta there are the touchdown's.
  PlannerState early = s;
  early.xc = kStart.xc_plus + 0.5 * g.adaptation.catch_min_advance;
  early.ly = 0.1;
  EXPECT_GT(plan_step(g, kG, kStart, early).xs_target, 0);
  // On the orbit, nothing changes.
  for (const double t : {0.0, 0.2, 0.4}) {
    const PlannerState o = on_orbit(g, t);
    EXPECT_EQ(plan_step(g, kG, kStart, o).xs_target, plan_step(without, kG, kStart, o).xs_target) << t;
  }
}

TEST(StepAdaptation, BelowTheNominalEnergyTheNextFootIsWhereTheComPassesItWithMargin) {
  GaitParameters g = adaptive();
  g.adaptation.low_energy_margin = 0.5;
  const GaitParameters without = adaptive();
  const Lip lip{g.z0, kG};
  const double k = std::sqrt(kG * g.z0);
  for (const double ly : {0.1, 0.16, 0.3}) {
    const StepPlacement<double> p = place_step<double>(g, lip, 0.02, ly);
    const double ly_plus = ly + (0.02 - p.xc_plus) * p.zc_dot;  // [PA eq. 16]
    EXPECT_NEAR(p.xc_plus, -0.5 * ly_plus / k, 1e-12) << ly;
    EXPECT_NEAR(ly_plus * ly_plus - k * k * p.xc_plus * p.xc_plus, 0.75 * ly_plus * ly_plus, 1e-12) << "the COM passes the foot";
    EXPECT_EQ(place_step<double>(without, lip, 0.02, ly).xc_plus, without.adaptation.xc_plus_max) << ly;
  }
  const StepPlacement<double> nominal = place_step<double>(g, lip, nominal_impact_x(g, lip), g.Ly_minus);
  EXPECT_NEAR(nominal.xc_plus, g.x_star, 1e-12) << "on the orbit, the paper's";
}

TEST(StepAdaptation, ASlowStepTheWidthBoundEndsWaitsMinStepTimeNotTheAdvance) {
  GaitParameters g = adaptive(), unguarded = adaptive();
  const GaitParameters without = adaptive();
  g.adaptation.min_step_time = 0.25;
  unguarded.adaptation.min_step_advance = 0;
  PlannerState s;
  s.xc = kStart.xc_plus + 0.03;  // 3 cm into the step, slow, and pushed outward
  s.ly = 0.45;
  s.yc = 0.1;
  s.lx = -0.2;
  s.t = 0.05;
  const GaitPlan a = plan_step(g, kG, kStart, s), b = plan_step(without, kG, kStart, s);
  const double t_width = plan_step(unguarded, kG, kStart, s).T;  // where the width bound alone ends it
  ASSERT_LT(t_width, 0.20);
  ASSERT_GT(b.ys_target, g.adaptation.step_width_max - 1e-9) << "the width bound acts";
  EXPECT_NEAR(b.xL_minus, kStart.xc_plus + g.adaptation.min_step_advance, 1e-9) << "without: not before the advance";
  EXPECT_NEAR(a.T, 0.20, 1e-9) << "with: 0.25 s after the step's start";
  EXPECT_LT(a.T, b.T);
  s.t = 0.15;  // 0.1 s left: the width bound's own time is later, and it holds
  EXPECT_NEAR(plan_step(g, kG, kStart, s).T, t_width, 1e-9);
}

TEST(StepAdaptation, PastMinStepTimeAStepTheWidthBoundEndsIsNotHeldForTheAdvance) {
  GaitParameters g = adaptive(), held = adaptive();
  g.adaptation.min_step_time = 0.15;  // controller.yaml's
  g.adaptation.land_on_bound = true;
  held.adaptation.min_step_time = 0;  // the advance alone
  PlannerState s;
  s.xc = kStart.xc_plus + 0.15;  // 5 cm short of min_step_advance, reached within 0.1 s
  s.ly = 0.6;
  s.yc = 0.15;
  s.lx = -0.45;  // pushed outward: the placement is past the bound already
  s.t = 0.2;     // past min_step_time (0.15 s) since the step's start
  const GaitPlan a = plan_step(g, kG, kStart, s), b = plan_step(held, kG, kStart, s);
  ASSERT_GT(b.T, 0.0) << "held for the advance";
  ASSERT_LT(b.T, g.adaptation.min_step_time);
  EXPECT_EQ(a.T, 0.0) << "due now";
  EXPECT_NEAR(a.ys_target, g.adaptation.step_width_max, 1e-12);
  s.t = 0.1;  // younger than min_step_time: held for the advance, as without the rule
  EXPECT_NEAR(plan_step(g, kG, kStart, s).T, plan_step(held, kG, kStart, s).T, 1e-12);
}

TEST(StepAdaptation, TheAdaptedPlanHasTheDerivativesOfItsFiniteDifferences) {
  // The width-bounded case (a root in the impact time) and the window case, in AutoDiff against
  // central differences of the plain plan: T, x_c-, x_s- and y_s- in each of (x_c, y_c, l_x, l_y).
  using AD = Eigen::AutoDiffScalar<Eigen::Vector4d>;
  const GaitParameters g = adaptive();
  PlannerState wide = on_orbit(g, 0.05);
  wide.lx -= 0.12;
  PlannerState fast = on_orbit(g, 0.05);
  fast.ly += 0.25;
  GaitParameters with_catch = g;
  with_catch.adaptation.catch_offset = 0.06;
  with_catch.adaptation.low_energy_margin = 0.5;
  PlannerState back = on_orbit(g, 0.05);
  back.ly = -0.1;
  for (const PlannerState& s0 : {wide, fast, back}) {
    PlannerStateT<AD> s;
    const double v[4] = {s0.xc, s0.yc, s0.lx, s0.ly};
    AD* f[4] = {&s.xc, &s.yc, &s.lx, &s.ly};
    for (int i = 0; i < 4; ++i) *f[i] = AD(v[i], 4, i);
    const GaitParameters& gp = &s0 == &back ? with_catch : g;
    const GaitPlanT<AD> p = plan_step<AD>(gp, kG, kStart, s);
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      double vp[4] = {v[0], v[1], v[2], v[3]}, vm[4] = {v[0], v[1], v[2], v[3]};
      vp[i] += h;
      vm[i] -= h;
      const GaitPlan a = plan_step(gp, kG, kStart, PlannerState{vp[0], vp[1], vp[2], vp[3]});
      const GaitPlan b = plan_step(gp, kG, kStart, PlannerState{vm[0], vm[1], vm[2], vm[3]});
      EXPECT_NEAR(p.T.derivatives()(i), (a.T - b.T) / (2 * h), 1e-4) << i;
      EXPECT_NEAR(p.xL_minus.derivatives()(i), (a.xL_minus - b.xL_minus) / (2 * h), 1e-4) << i;
      EXPECT_NEAR(p.xs_target.derivatives()(i), (a.xs_target - b.xs_target) / (2 * h), 1e-4) << i;
      EXPECT_NEAR(p.ys_target.derivatives()(i), (a.ys_target - b.ys_target) / (2 * h), 1e-4) << i;
    }
  }
}

}  // namespace
}  // namespace pivot

namespace pivot {
namespace {

TEST(StepAdaptation, ItsSettingsAreReadFromTheControllerFileAndCheckedByName) {
  const GaitParameters g = load_gait_parameters(YamlReader::from_string(
      "step_adaptation: {enabled: true, impact_window: 0.02, zc_dot_min: -0.8, zc_dot_max: 0.2, xc_plus_min: -0.3,\n"
      "                  xc_plus_max: -0.05, step_width_max: 0.3, min_step_advance: 0.1, due_overshoot: 0.01,\n"
      "                  min_step_time: 0.2, low_energy_margin: 0.4, catch_offset: 0.05, catch_min_advance: 0.04,\n"
      "                  step_cross_max: 0.25, land_on_bound: true, due_on_target: true}\n",
      "test"));
  EXPECT_TRUE(g.adaptation.enabled);
  EXPECT_DOUBLE_EQ(g.adaptation.impact_window, 0.02);
  EXPECT_DOUBLE_EQ(g.adaptation.zc_dot_min, -0.8);
  EXPECT_DOUBLE_EQ(g.adaptation.zc_dot_max, 0.2);
  EXPECT_DOUBLE_EQ(g.adaptation.xc_plus_min, -0.3);
  EXPECT_DOUBLE_EQ(g.adaptation.xc_plus_max, -0.05);
  EXPECT_DOUBLE_EQ(g.adaptation.step_width_max, 0.3);
  EXPECT_DOUBLE_EQ(g.adaptation.min_step_advance, 0.1);
  EXPECT_DOUBLE_EQ(g.adaptation.due_overshoot, 0.01);
  EXPECT_DOUBLE_EQ(g.adaptation.min_step_time, 0.2);
  EXPECT_DOUBLE_EQ(g.adaptation.low_energy_margin, 0.4);
  EXPECT_DOUBLE_EQ(g.adaptation.catch_offset, 0.05);
  EXPECT_DOUBLE_EQ(g.adaptation.catch_min_advance, 0.04);
  EXPECT_DOUBLE_EQ(g.adaptation.step_cross_max, 0.25);
  EXPECT_TRUE(g.adaptation.land_on_bound);
  EXPECT_TRUE(g.adaptation.due_on_target);
  EXPECT_FALSE(load_gait_parameters(YamlReader::from_string("z0: 0.7\n", "test")).adaptation.enabled) << "off unless asked";
  EXPECT_THROW(load_gait_parameters(YamlReader::from_string("step_adaptation: {enable: true}\n", "test")), std::exception)
      << "a misspelt key is refused";
  const auto refused = [](const char* yaml, const char* name) {
    try {
      load_gait_parameters(YamlReader::from_string(yaml, "test"));
      ADD_FAILURE() << name << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  refused("step_adaptation: {impact_window: 1.0}\n", "impact_window");
  refused("step_adaptation: {zc_dot_min: 0.5}\n", "zc_dot_min");
  refused("step_adaptation: {xc_plus_max: -0.5}\n", "xc_plus_max");
  refused("step_adaptation: {step_width_max: 5}\n", "step_width_max");
  refused("step_adaptation: {min_step_advance: -1}\n", "min_step_advance");
  refused("step_adaptation: {min_step_time: 5}\n", "min_step_time");
  refused("step_adaptation: {low_energy_margin: 1.5}\n", "low_energy_margin");
  refused("step_adaptation: {catch_offset: -0.1}\n", "catch_offset");
  refused("step_adaptation: {step_cross_max: -0.1}\n", "step_cross_max");
}

}  // namespace
}  // namespace pivot
