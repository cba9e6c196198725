// The swing foot's desired trajectories (plan_step, GaitParameters::swing_profile and
// late_touchdown.lift_from_foot): each profile from the step's start to its target with the
// slopes it promises, z_s^d from the foot's measured start height, their AutoDiff derivatives
// against finite differences, and the controller-file keys.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/controller/gait_planner.hpp"

namespace pivot {
namespace {

constexpr double kG = 9.81;
const PlannerState kState{-0.18, 0.10, 0.18, 0.70};  // a post-impact state of Sec. V-A
const StepStart kStart{.xc_plus = -0.18, .xs_plus = -0.39, .ys_plus = 0.21, .zs_plus = 0.05, .zc_plus = 0.66};

GaitParameters with_profile(SwingProfile profile) {
  GaitParameters g;
  g.lateral_law = LateralLaw::Capture;
  g.swing_profile = profile;
  return g;
}

TEST(SwingTrajectory, EachProfileRunsFromTheStartToTheTargetWithItsSlopes) {
  for (const SwingProfile profile : {SwingProfile::Linear, SwingProfile::Smooth, SwingProfile::Landing, SwingProfile::Lift}) {
    const GaitPlan p = plan_step(with_profile(profile), kG, kStart, kState);
    ASSERT_TRUE(p.valid) << p.reason;
    const double x0 = kStart.xc_plus, x1 = p.x_end, span = x1 - x0;
    for (const auto& [poly, v0, v1] : {std::tuple{p.xs_d, kStart.xs_plus, p.xs_target}, std::tuple{p.ys_d, kStart.ys_plus, p.ys_target}}) {
      const double mean_slope = (v1 - v0) / span;
      EXPECT_NEAR(poly.value(x0), v0, 1e-12);
      EXPECT_NEAR(poly.value(x1), v1, 1e-12);
      const bool at_rest_start = profile == SwingProfile::Smooth || profile == SwingProfile::Lift;
      const bool line_end = profile == SwingProfile::Linear || profile == SwingProfile::Lift;
      const double start_slope = at_rest_start ? 0.0 : mean_slope;
      const double end_slope = line_end ? mean_slope : 0.0;
      EXPECT_NEAR(poly.d1(x0), start_slope, 1e-9) << "leaves the ground as promised";
      EXPECT_NEAR(poly.d1(x1), end_slope, 1e-9) << "lands at rest in the stance frame (or, linear and lift, moving as the line)";
      // d1 and d2 are the polynomial's derivatives (central differences at mid-step).
      const double xm = x0 + 0.4 * span, h = 1e-6;
      EXPECT_NEAR(poly.d1(xm), (poly.value(xm + h) - poly.value(xm - h)) / (2 * h), 1e-6);
      EXPECT_NEAR(poly.d2(xm), (poly.d1(xm + h) - poly.d1(xm - h)) / (2 * h), 1e-5);
      // Monotone from start to target: never behind the start nor past the target.
      for (int k = 0; k <= 50; ++k) {
        const double s = (poly.value(x0 + span * k / 50.0) - v0) / (v1 - v0);
        EXPECT_GE(s, -1e-12);
        EXPECT_LE(s, 1 + 1e-12);
      }
    }
  }
}

TEST(SwingTrajectory, LiftFromFootStartsTheSwingHeightWhereTheFootIs) {
  GaitParameters g = with_profile(SwingProfile::Linear);
  const GaitPlan paper = plan_step(g, kG, kStart, kState);
  const double x0 = kStart.xc_plus, x1 = paper.x_end, xm = 0.5 * (x0 + x1);
  EXPECT_NEAR(paper.zs_d.value(x0), 0, 1e-12) << "off: from the stance foot's level, whatever the foot's height";
  EXPECT_NEAR(paper.zs_d.value(xm), g.zs_max, 1e-12);
  g.late_touchdown.lift_from_foot = true;
  for (const double z0 : {0.05, 0.02}) {
    StepStart start = kStart;
    start.zs_plus = z0;  // after a step down, on a downhill slope
    const GaitPlan p = plan_step(g, kG, start, kState);
    EXPECT_NEAR(p.zs_d.value(x0), z0, 1e-12) << "from the foot's height at the step's start";
    EXPECT_NEAR(p.zs_d.value(x1), 0, 1e-12) << "to the stance foot's level";
    EXPECT_NEAR(p.zs_d.value(xm), g.zs_max + 0.5 * z0, 1e-12) << "the apex rides on the line between them";
    EXPECT_NEAR(p.x_end, x1, 1e-12) << "the timing is the plan's, not the foot's";
  }
  StepStart below = kStart;
  below.zs_plus = -0.05;  // after a step up: lifted to the stance level at once, over the edge it stepped up
  const GaitPlan up = plan_step(g, kG, below, kState);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(up.zs_d.k[i], paper.zs_d.k[i], 1e-12) << "a foot below the stance level: the paper's";
  StepStart flat = kStart;
  flat.zs_plus = 0;
  const GaitPlan on_flat = plan_step(g, kG, flat, kState);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(on_flat.zs_d.k[i], paper.zs_d.k[i], 1e-12) << "a foot on the stance level: the paper's";
}

TEST(SwingTrajectory, ComFromStartRaisesALowComOverTheStep) {
  GaitParameters g = with_profile(SwingProfile::Linear);
  const GaitPlan paper = plan_step(g, kG, kStart, kState);
  g.late_touchdown.com_from_start = true;
  const double x0 = kStart.xc_plus, x1 = paper.x_end;
  StepStart low = kStart;
  low.zc_plus = g.z0 - 0.04;  // after a step up, uphill
  const GaitPlan p = plan_step(g, kG, low, kState);
  EXPECT_NEAR(p.zc_d.value(x0), low.zc_plus, 1e-12) << "from where the COM is";
  EXPECT_NEAR(p.zc_d.value(x1), g.z0, 1e-12) << "to z0 at the plan's touchdown";
  EXPECT_NEAR(p.zc_d.d1(x0), 0, 1e-9);
  EXPECT_NEAR(p.zc_d.d1(x1), 0, 1e-9) << "at rest at both ends: late touchdown's tangent is level";
  for (int k = 1; k < 50; ++k) EXPECT_GT(p.zc_d.d1(x0 + (x1 - x0) * k / 50.0), 0) << "rising throughout";
  for (const double z : {g.z0 + 0.04, g.z0}) {  // a COM above z0 (after a step down) is brought down at once
    StepStart high = kStart;
    high.zc_plus = z;
    const GaitPlan q = plan_step(g, kG, high, kState);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(q.zc_d.k[i], paper.zc_d.k[i]) << "the paper's z_c^d = z0";
  }
  g.late_touchdown.com_from_start = false;
  const GaitPlan off = plan_step(g, kG, low, kState);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(off.zc_d.k[i], paper.zc_d.k[i]) << "off: z0 whatever the COM's height";
  EXPECT_TRUE(
      load_gait_parameters(YamlReader::from_string("late_touchdown: {com_from_start: true}\n", "test")).late_touchdown.com_from_start);
}

TEST(SwingTrajectory, TheCoefficientsHaveTheDerivativesOfTheirFiniteDifferences) {
  // The exact Lie derivatives differentiate the plan in (x_c, y_c, l_x, l_y): each profile's
  // coefficients in AutoDiff against central differences of the plain plan.
  using AD = Eigen::AutoDiffScalar<Eigen::Vector4d>;
  for (const SwingProfile profile : {SwingProfile::Linear, SwingProfile::Smooth, SwingProfile::Landing, SwingProfile::Lift}) {
    GaitParameters g = with_profile(profile);
    g.late_touchdown.lift_from_foot = true;
    g.late_touchdown.com_from_start = true;
    PlannerStateT<AD> s;
    const double v[4] = {kState.xc + 0.05, kState.yc, kState.lx, kState.ly};
    AD* f[4] = {&s.xc, &s.yc, &s.lx, &s.ly};
    for (int i = 0; i < 4; ++i) *f[i] = AD(v[i], 4, i);
    const GaitPlanT<AD> p = plan_step<AD>(g, kG, kStart, s);
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      double vp[4] = {v[0], v[1], v[2], v[3]}, vm[4] = {v[0], v[1], v[2], v[3]};
      vp[i] += h;
      vm[i] -= h;
      const GaitPlan a = plan_step(g, kG, kStart, PlannerState{vp[0], vp[1], vp[2], vp[3]});
      const GaitPlan b = plan_step(g, kG, kStart, PlannerState{vm[0], vm[1], vm[2], vm[3]});
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(p.xs_d.k[k].derivatives()(i), (a.xs_d.k[k] - b.xs_d.k[k]) / (2 * h), 1e-3 * (1 + std::abs(a.xs_d.k[k]))) << k;
        EXPECT_NEAR(p.ys_d.k[k].derivatives()(i), (a.ys_d.k[k] - b.ys_d.k[k]) / (2 * h), 1e-3 * (1 + std::abs(a.ys_d.k[k]))) << k;
      }
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(p.zs_d.k[k].derivatives()(i), (a.zs_d.k[k] - b.zs_d.k[k]) / (2 * h), 1e-3 * (1 + std::abs(a.zs_d.k[k]))) << k;
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(p.zc_d.k[k].derivatives()(i), (a.zc_d.k[k] - b.zc_d.k[k]) / (2 * h), 1e-3 * (1 + std::abs(a.zc_d.k[k]))) << k;
    }
  }
}

TEST(SwingTrajectory, ItsSettingsAreReadFromTheControllerFileAndCheckedByName) {
  const GaitParameters g =
      load_gait_parameters(YamlReader::from_string("swing_profile: landing\nlate_touchdown: {lift_from_foot: true}\n", "test"));
  EXPECT_EQ(g.swing_profile, SwingProfile::Landing);
  EXPECT_TRUE(g.late_touchdown.lift_from_foot);
  EXPECT_FALSE(g.late_touchdown.enabled) << "independent of late touchdown's own switch";
  EXPECT_EQ(load_gait_parameters(YamlReader::from_string("swing_profile: smooth\n", "test")).swing_profile, SwingProfile::Smooth);
  EXPECT_EQ(load_gait_parameters(YamlReader::from_string("swing_profile: lift\n", "test")).swing_profile, SwingProfile::Lift);
  const GaitParameters paper = load_gait_parameters(YamlReader::from_string("z0: 0.7\n", "test"));
  EXPECT_EQ(paper.swing_profile, SwingProfile::Linear) << "the paper's unless asked";
  EXPECT_FALSE(paper.late_touchdown.lift_from_foot);
  try {
    load_gait_parameters(YamlReader::from_string("swing_profile: cubic\n", "test"));
    ADD_FAILURE() << "an unknown profile accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("swing_profile"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pivot
