// The controller's pieces: LIP closed forms [PA eq. 24] [PA eq. 25] [PA eq. 26] against integration, momentum transfer
// [PA eq. 13] [PA eq. 14] [PA eq. 15] [PA eq. 16] [PA eq. 17] [PA eq. 18] against the impact map, the Lie derivatives and feedback linearization [PA eq. 31]
// against the ODE plant, and the MPC [PA eq. 32] [PA eq. 33].
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "pivot/controller/momentum_transfer.hpp"
#include "pivot/controller/walking_controller.hpp"
#include "pivot/model/impact_map.hpp"
#include "pivot/plant/ode_plant.hpp"
#include "pivot/sim/walking_simulation.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {

// RK4 of the LIP x_ddot = (g/z0) x.
std::pair<double, double> integrate_lip(double x, double v, double w2, double T, int n = 20000) {
  const double h = T / n;
  for (int i = 0; i < n; ++i) {
    const double k1x = v, k1v = w2 * x;
    const double k2x = v + 0.5 * h * k1v, k2v = w2 * (x + 0.5 * h * k1x);
    const double k3x = v + 0.5 * h * k2v, k3v = w2 * (x + 0.5 * h * k2x);
    const double k4x = v + h * k3v, k4v = w2 * (x + h * k3x);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return {x, v};
}

// A pre-impact state: swing foot on the ground ahead.
CanonicalState pre_impact_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  PostImpactTargets t;
  t.com = Eigen::Vector3d(0.19 + 0.02 * u(rng), 0.1 + 0.02 * u(rng), 0.69 + 0.01 * u(rng));
  t.momentum_per_mass = Eigen::Vector2d(-0.2 + 0.05 * u(rng), 0.75 + 0.05 * u(rng));
  t.com_vertical_velocity = -0.13 + 0.05 * u(rng);
  t.swing_foot = Eigen::Vector3d(0.38 + 0.02 * u(rng), 0.21 + 0.02 * u(rng), 0.0);
  t.swing_foot_velocity = Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), -0.3 + 0.1 * u(rng));
  t.guess << 0.0, 0.3, -0.4, 0.1, 0.0, 0.0, -0.5, 0.3;
  return solve_post_impact_state(robot(), t).state;
}

GaitPlan nominal_plan(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  GaitParameters g;
  const StepStart start = WalkingController::step_start_of(robot(), 0, q);
  return plan_step(g, robot().params().gravity, start, WalkingController::planner_state(robot(), q, qd));
}

}  // namespace

TEST(Lip, TimeToImpactAndPositionMatchIntegration) {
  const Lip lip{0.7, 9.81};
  const double w2 = lip.g / lip.z0;
  for (double x0 : {-0.2, -0.18, -0.1})
    for (double ly : {0.6, 0.7, 0.8}) {
      const double ly_minus = 0.75;
      const double xm = x_at_momentum(lip, x0, ly, ly_minus);      // [PA eq. 25]
      const double T = time_to_impact(lip, x0, ly, xm, ly_minus);  // [PA eq. 24]
      if (ly * ly - lip.g * lip.z0 * x0 * x0 > ly_minus * ly_minus) {
        // The momentum never drops to Ly- (it passes over the pivot faster): no impact.
        EXPECT_TRUE(std::isnan(xm));
        continue;
      }
      ASSERT_TRUE(std::isfinite(T) && T > 0) << x0 << " " << ly;
      const auto [x, v] = integrate_lip(x0, ly / lip.z0, w2, T);  // l_y = z0 x_dot
      EXPECT_NEAR(x, xm, 1e-9);
      EXPECT_NEAR(v * lip.z0, ly_minus, 1e-9);
      const SagittalLip s = SagittalLip::from(lip, x0, ly);  // [PA eq. 8] [PA eq. 9] [PA eq. 10] [PA eq. 11]
      EXPECT_NEAR(s.x(lip, T), xm, 1e-12);
      EXPECT_NEAR(s.ly(lip, T), ly_minus, 1e-12);
    }
}

TEST(Lip, LateralPredictionMatchesIntegration) {
  // l_x = -z0 y_dot ([PA eq. 1] at constant height): the corrected [PA eq. 26].
  const Lip lip{0.7, 9.81};
  for (double y0 : {0.08, 0.1, 0.12})
    for (double lx : {0.1, 0.18, 0.25}) {
      const double T = 0.45;
      const auto [y, v] = integrate_lip(y0, -lx / lip.z0, lip.g / lip.z0, T);
      const LateralLip l = LateralLip::from(lip, y0, lx);
      EXPECT_NEAR(l.y(lip, T), y, 1e-9);
      EXPECT_NEAR(l.lx(lip, T), -lip.z0 * v, 1e-9);
    }
}

TEST(Lip, AngularMomentumSignsFollowEquationOne) {
  // On the model, at constant height and no centroidal momentum: L_y = m z0 x_dot, L_x = -m z0 y_dot.
  const Eigen::Vector3d r(0.05, 0.1, 0.7), v(1.0, -0.3, 0.0);
  const Eigen::Vector3d L = r.cross(v);  // per unit mass
  EXPECT_NEAR(L.y(), 0.7 * v.x() - r.x() * v.z(), 1e-12);
  EXPECT_NEAR(L.x(), -0.7 * v.y() + r.y() * v.z(), 1e-12);
}

TEST(MomentumTransfer, MatchesTheImpactMap) {
  std::mt19937 rng(31);
  const double m = robot().total_mass();
  for (int k = 0; k < 10; ++k) {
    const CanonicalState pre = pre_impact_state(rng);
    StanceFrame f;
    const ImpactResult r = impact(robot(), f, pre.q, pre.qd);
    const Eigen::Vector3d Lm = robot().angular_momentum<double>(pre.q, pre.qd);
    const Eigen::Vector3d rc = robot().com<double>(pre.q), vc = robot().com_velocity<double>(pre.q, pre.qd);
    const Eigen::Vector3d rs = robot().swing_foot<double>(pre.q);
    const MomentumTransfer mt = momentum_transfer(Lm, rc, vc, rs, m);  // [PA eq. 13] [PA eq. 14]
    // The model's post-impact L and r_c in the new frame, expressed in the old frame's axes.
    const Eigen::Vector3d Lp = f.pseudo_from_world(r.frame.pseudo_to_world(robot().angular_momentum<double>(r.q, r.qd)));
    const Eigen::Vector3d rcp = f.vector_from_world(r.frame.vector_to_world(robot().com<double>(r.q)));
    EXPECT_LT((rcp - mt.rc_plus).norm(), 1e-10);
    // Exact along x and along the new pivot's second axis; the yaw-blocking impulse acts about n.
    const Eigen::Vector3d a2 = f.vector_from_world(r.frame.vector_to_world(Eigen::Vector3d(0, std::cos(r.q(0)), std::sin(r.q(0)))));
    EXPECT_NEAR(Lp.x(), mt.L_plus.x(), 1e-9 * m);
    EXPECT_NEAR(Lp.dot(a2), mt.L_plus.dot(a2), 1e-9 * m);
    EXPECT_NEAR(Lp.y(), mt.L_plus.y(), 0.01 * std::abs(mt.L_plus.y()));
    // Planar forms [PA eq. 15] [PA eq. 16] [PA eq. 17] [PA eq. 18] on flat ground (z_s- = 0).
    EXPECT_NEAR(xc_plus(rc.x(), rs.x()), mt.rc_plus.x(), 1e-12);
    EXPECT_NEAR(yc_plus(rc.y(), rs.y()), mt.rc_plus.y(), 1e-12);
    EXPECT_NEAR(Ly_plus(Lm.y(), rs.x(), vc.z(), m), mt.L_plus.y(), 1e-9 * m);
    EXPECT_NEAR(Lx_plus(Lm.x(), rs.y(), vc.z(), m), mt.L_plus.x(), 1e-9 * m);
  }
}

TEST(GaitPlanner, PaperNumbers) {
  // Sec. V-A from x_c+ = -0.18, L_y/m = 0.70, y_c = 0.10, L_x/m = 0.18 (the LIP check).
  GaitParameters g;
  StepStart start;
  const GaitPlan p = plan_step(g, 9.81, start, PlannerState{-0.18, 0.10, 0.18, 0.70});
  EXPECT_TRUE(p.valid) << p.reason;
  EXPECT_NEAR(p.T, 0.46, 0.01);
  EXPECT_NEAR(p.xL_minus, 0.207, 0.002);
  EXPECT_NEAR(p.xs_target, 0.387, 0.003);
  EXPECT_NEAR(p.zc_dot_target, -0.13, 0.005);
  EXPECT_NEAR(p.yL_minus, 0.10, 0.01);
  EXPECT_LT(p.lx_minus, 0);  // moving away from the stance foot at impact
  // (34) widens the step with |L_x-|.
  const GaitPlan wider = plan_step(g, 9.81, start, PlannerState{-0.18, 0.10, 0.10, 0.70});
  EXPECT_GT(std::abs(wider.lx_minus), std::abs(p.lx_minus));
  EXPECT_GT(wider.yc_star, p.yc_star);
  // Trajectories: z_s^d zero at both ends, apex zs_max in the middle; x_s^d from start to target.
  EXPECT_NEAR(p.zs_d.value(start.xc_plus), 0, 1e-12);
  EXPECT_NEAR(p.zs_d.value(p.xL_minus), 0, 1e-12);
  EXPECT_NEAR(p.zs_d.value(0.5 * (start.xc_plus + p.xL_minus)), g.zs_max, 1e-12);
  EXPECT_NEAR(p.xs_d.value(start.xc_plus), start.xs_plus, 1e-12);
  EXPECT_NEAR(p.xs_d.value(p.xL_minus), p.xs_target, 1e-12);
  EXPECT_NEAR(p.ys_d.value(p.xL_minus), p.ys_target, 1e-12);
}

TEST(Outputs, LieDerivativesPredictTheOdePlantsOutputAcceleration) {
  // y_ddot = Lf2 + LgLf u, measured on ODE by central differences of y_dot = J(q) qd with the
  // plan frozen, after ODE's constraint stabilisation has settled (see ode_physics_test).
  std::mt19937 rng(41);
  OdePlant plant(robot(), PlantConfig{});
  double worst = 0, worst_fl = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = test::random_posture(rng, 0.15), qd = test::random_velocity(rng, 0.5);
    const GaitPlan plan = nominal_plan(q, qd);
    for (int mode = 0; mode < 2; ++mode) {
      JointVector u;
      OutputVector mu = test::random_velocity(rng, 3.0).head(6);
      if (mode == 0)
        u = test::random_velocity(rng, 40.0).head(6);
      else
        u = feedback_linearization(output_dynamics(robot(), plan, q, qd), mu);  // (31) at the start state
      plant.reset(StanceFrame{}, q, qd);
      const double h = 1e-5;
      for (int i = 0; i < 39; ++i) plant.step(physical_from_actuated(u, Leg::Right), h);
      const CanonicalState a = plant.state();
      plant.step(physical_from_actuated(u, Leg::Right), h);
      const CanonicalState b = plant.state();
      plant.step(physical_from_actuated(u, Leg::Right), h);
      const CanonicalState c = plant.state();
      ASSERT_FALSE(plant.fallen());
      const OdePlant::ImpactRecord none{};
      (void)none;
      const OutputVector yd_a = output_dynamics(robot(), plan, a.q, a.qd).y_dot;
      const OutputVector yd_c = output_dynamics(robot(), plan, c.q, c.qd).y_dot;
      const OutputVector ydd_ode = (yd_c - yd_a) / (2 * h);
      const OutputDynamics o = output_dynamics(robot(), plan, b.q, b.qd);
      const OutputVector ydd_model = o.Lf2 + o.LgLf * u;
      const double err = (ydd_ode - ydd_model).norm() / ydd_model.norm();
      EXPECT_LT(err, 0.01) << "ode   " << ydd_ode.transpose() << "\nmodel " << ydd_model.transpose();
      worst = std::max(worst, err);
      if (mode == 1) {
        // Feedback linearization: the plant's output acceleration is mu (up to the 0.4 ms of
        // state change since the torque was computed).
        const OutputVector mu_b = o.Lf2 + o.LgLf * u;
        const double e2 = (ydd_ode - mu).norm() / mu.norm();
        EXPECT_LT(e2, 0.05) << "mu " << mu.transpose() << "\nydd " << ydd_ode.transpose() << "\nmodel at b " << mu_b.transpose();
        worst_fl = std::max(worst_fl, e2);
      }
    }
  }
  std::printf("[ measured ] output acceleration: Lie derivatives vs ODE %.2e; FL y_ddot vs mu %.2e\n", worst, worst_fl);
}

TEST(Outputs, ExactFormDifferentiatesThroughThePlanner) {
  // With k = k(x_c, y_c, L_x, L_y): y_dot against the time derivative of y along the ODE plant,
  // and y_ddot = Lf2 + LgLf u (dL/dt from [PA eq. 2]).
  std::mt19937 rng(43);
  OdePlant plant(robot(), PlantConfig{});
  const GaitParameters g;
  double worst_yd = 0, worst_ydd = 0;
  // States near the walking orbit (the planner is only meaningful there).
  const CanonicalState walking = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking").state;
  for (int trial = 0; trial < 8; ++trial) {
    const CanonicalState s0 = perturbed_state(walking, rng);
    const Eigen::VectorXd q = s0.q, qd = s0.qd;
    const StepStart start = WalkingController::step_start_of(robot(), 0, q);
    const JointVector u = test::random_velocity(rng, 40.0).head(6);
    plant.reset(StanceFrame{}, q, qd);
    const double h = 1e-5;
    for (int i = 0; i < 39; ++i) plant.step(physical_from_actuated(u, Leg::Right), h);
    const CanonicalState a = plant.state();
    plant.step(physical_from_actuated(u, Leg::Right), h);
    const CanonicalState b = plant.state();
    plant.step(physical_from_actuated(u, Leg::Right), h);
    const CanonicalState c = plant.state();
    const OutputDynamics oa = output_dynamics_exact(robot(), g, start, a.q, a.qd);
    const OutputDynamics ob = output_dynamics_exact(robot(), g, start, b.q, b.qd);
    const OutputDynamics oc = output_dynamics_exact(robot(), g, start, c.q, c.qd);
    const OutputVector yd_fd = (oc.y - oa.y) / (2 * h);
    const double e1 = (yd_fd - ob.y_dot).norm() / ob.y_dot.norm();
    const OutputVector ydd_fd = (oc.y_dot - oa.y_dot) / (2 * h);
    const OutputVector ydd = ob.Lf2 + ob.LgLf * u;
    const double e2 = (ydd_fd - ydd).norm() / ydd.norm();
    EXPECT_LT(e1, 0.01);
    EXPECT_LT(e2, 0.01) << "fd    " << ydd_fd.transpose() << "\nmodel " << ydd.transpose();
    worst_yd = std::max(worst_yd, e1);
    worst_ydd = std::max(worst_ydd, e2);
    // The frozen form at the same state differs by the planner's motion dk/dt.
    const GaitPlan plan = plan_step(g, robot().params().gravity, start, WalkingController::planner_state(robot(), b.q, b.qd));
    const OutputDynamics of = output_dynamics(robot(), plan, b.q, b.qd);
    EXPECT_LT((of.y - ob.y).norm(), 1e-12);
  }
  std::printf("[ measured ] exact form: y_dot vs d/dt y %.2e, y_ddot vs Lf2 + LgLf u %.2e\n", worst_yd, worst_ydd);
}

TEST(Outputs, ThePivotMomentIsTheChangeOfAngularMomentumAboutTheBlockedAxisOnly) {
  // L_dot = A qdd + b against a central difference of L along the model's motion; on the pinned
  // model the ground's moment L_dot - tau_gravity lies along the blocked axis n ([PA eq. 1]), and
  // m_n = Mn_u u + mn_0 is its size.
  std::mt19937 rng(47);
  const CanonicalState walking = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking").state;
  double worst_rate = 0, worst_perp = 0, worst_mn = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const CanonicalState s = perturbed_state(walking, rng, 0.3, 0.1);
    const JointVector u = test::random_velocity(rng, 60.0).head(6);
    const Eigen::VectorXd qdd = robot().forward_dynamics<double>(s.q, s.qd, u);
    const GaitPlan plan = plan_step(GaitParameters{}, robot().params().gravity, WalkingController::step_start_of(robot(), 0, s.q),
                                    WalkingController::planner_state(robot(), s.q, s.qd));
    const OutputDynamics o = output_dynamics(robot(), plan, s.q, s.qd);
    const double h = 1e-5;
    auto L_at = [&](double t) {
      const Eigen::VectorXd q = s.q + t * s.qd + 0.5 * t * t * qdd, qd = s.qd + t * qdd;
      return robot().angular_momentum<double>(q, qd);
    };
    const Eigen::Vector3d Ldot_fd = (L_at(h) - L_at(-h)) / (2 * h);
    const Eigen::Vector3d Ldot = o.L_qdd * qdd + o.L_bias;
    const double scale = std::max(1.0, Ldot_fd.norm());
    worst_rate = std::max(worst_rate, (Ldot - Ldot_fd).norm() / scale);
    const Eigen::Vector3d m = Ldot - o.gravity_moment;
    worst_perp = std::max(worst_perp, m.cross(o.blocked_axis).norm() / std::max(1.0, m.norm()));
    worst_mn = std::max(worst_mn, std::abs((o.Mn_u * u)(0) + o.mn_0 - m.dot(o.blocked_axis)) / std::max(1.0, m.norm()));
  }
  std::printf("[ measured ] pivot moment: L_dot vs central difference %.2e, off the blocked axis %.2e, m_n affine in u %.2e\n", worst_rate,
              worst_perp, worst_mn);
  EXPECT_LT(worst_rate, 1e-6);
  EXPECT_LT(worst_perp, 1e-6) << "the pin holds a moment about n only";
  EXPECT_LT(worst_mn, 1e-9);
}

TEST(Outputs, FeedbackLinearizationIsExactOnTheModel) {
  std::mt19937 rng(42);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = test::random_posture(rng, 0.2), qd = test::random_velocity(rng);
    const GaitPlan plan = nominal_plan(q, qd);
    const OutputDynamics o = output_dynamics(robot(), plan, q, qd);
    const OutputVector mu = test::random_velocity(rng, 5.0).head(6);
    const JointVector u = feedback_linearization(o, mu);
    const Eigen::VectorXd qdd = robot().forward_dynamics<double>(q, qd, u);
    EXPECT_LT((o.J * qdd + o.J_dot_qd - mu).norm(), 1e-8 * std::max(1.0, mu.norm()));
  }
}

MpcConfig all_steps_config() {
  MpcConfig c;
  c.bounds_all_steps = true;  // the paper's problem: bounds at every k, coupled QP by Ipopt
  return c;
}

TEST(Mpc, RandomProblemsRespectTorqueBoundsAndTheEquality) {
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> u(-1, 1);
  MpcSolver solver(all_steps_config());
  int ipopt_used = 0;
  for (int k = 0; k < 30; ++k) {
    MpcProblem p;
    for (int i = 0; i < 6; ++i) {
      p.y(i) = 0.02 * u(rng);
      p.y_dot(i) = 0.2 * u(rng);
    }
    p.horizon = 5 + k % 20;
    p.equality_target = -0.13;
    Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Random() * 3 + 10 * Eigen::Matrix<double, 6, 6>::Identity();
    p.A0 = M;
    for (int i = 0; i < 6; ++i) p.b0(i) = 100 * u(rng);
    const MpcSolution s = solver.solve(p);
    ASSERT_TRUE(s.mu.allFinite());
    EXPECT_LE(s.max_abs_torque, p.u_max + 1e-3) << mpc_status_name(s.status);
    EXPECT_LT(std::abs(s.slack), 1e-3);
    if (s.status != MpcStatus::ClosedForm) ++ipopt_used;
  }
  EXPECT_GT(ipopt_used, 0) << "the random set should exercise the bounded case";
}

TEST(Mpc, ClosedFormIsTheQpOptimumWhenNoBoundIsActive) {
  MpcSolver solver(all_steps_config());
  MpcProblem p;
  p.y << 0.01, -0.005, 0.002, 0.001, 0.003, -0.002;
  p.y_dot << 0.05, 0.02, -0.1, -0.05, 0.01, 0.0;
  p.horizon = 20;
  p.equality_target = -0.1;
  p.u_max = 1e6;
  const MpcSolution a = solver.solve(p);
  ASSERT_EQ(a.status, MpcStatus::ClosedForm);
  const MpcSolution b = solver.solve_with_ipopt(p);
  EXPECT_LT((a.mu - b.mu).norm(), 1e-4 * std::max(1.0, a.mu.norm()));
  EXPECT_NEAR(a.cost, b.cost, 1e-6 * std::abs(a.cost));
}

TEST(Mpc, InfeasibleEqualityGivesABoundedAnswerWithSlack) {
  MpcSolver solver(all_steps_config());
  MpcProblem p;
  p.horizon = 1;
  p.last_step = 0.002;
  p.equality_target = -50;  // unreachable in 2 ms within the torque bounds
  p.A0 = Eigen::Matrix<double, 6, 6>::Identity() * 10;
  const MpcSolution s = solver.solve(p);
  ASSERT_TRUE(s.mu.allFinite());
  EXPECT_LE(s.max_abs_torque, p.u_max + 1e-3);
  EXPECT_GT(std::abs(s.slack), 1.0);
}

// The shipped path (bounds: first_step): Hildreth's dual coordinate ascent on the reduced
// 6-variable QP must find the optimum of the first-step problem, as Ipopt does on the full
// 6N-variable form of the same problem, on random problems whose bounds are active.
TEST(Mpc, FirstStepQpMatchesIpoptOnRandomProblemsWithActiveBounds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  MpcSolver solver(MpcConfig{});
  ASSERT_FALSE(solver.config().bounds_all_steps);
  int bounded = 0, with_contact = 0;
  for (int k = 0; k < 40; ++k) {
    MpcProblem p;
    for (int i = 0; i < 6; ++i) {
      p.y(i) = 0.03 * u(rng);
      p.y_dot(i) = 0.3 * u(rng);
    }
    p.horizon = 3 + k % 25;
    p.equality_target = -0.13;
    const Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Random() * 3 + 10 * Eigen::Matrix<double, 6, 6>::Identity();
    p.A0 = M;
    for (int i = 0; i < 6; ++i) p.b0(i) = 150 * u(rng);
    if (k % 2) {  // contact rows too: a normal force and a friction pyramid
      p.contact = true;
      p.F_mu = Eigen::Matrix<double, 3, 6>::Random() * 5;
      p.f_0 = Eigen::Vector3d(20 * u(rng), 20 * u(rng), 600 + 50 * u(rng));
      p.fz_min = 50;
      ++with_contact;
    }
    const MpcSolution a = solver.solve(p);
    if (a.status == MpcStatus::ClosedForm) continue;
    ASSERT_EQ(a.status, MpcStatus::FirstStepQp) << "problem " << k;
    ++bounded;
    const MpcSolution b = solver.solve_first_step_with_ipopt(p);
    ASSERT_TRUE(b.status == MpcStatus::IpoptOptimal || b.status == MpcStatus::IpoptAcceptable) << "problem " << k;
    EXPECT_LE(a.max_violation, 1e-6) << "problem " << k;
    EXPECT_LE(b.max_violation, 1e-6) << "problem " << k;
    // Same optimum. The cost is compared, not mu_0: Ipopt (an interior-point method) stops a
    // few 1e-6 inside the active bounds, where the cost is flat enough that mu_0 differs by
    // ~1e-2 while the cost agrees to 1e-7; Hildreth's answer lies on the bound and is never
    // worse than Ipopt's.
    EXPECT_LE(a.cost, b.cost + 1e-9 * std::max(1.0, std::abs(b.cost)))
        << "problem " << k << ": Hildreth " << a.iterations << " iterations, cost " << a.cost << "; Ipopt " << b.iterations
        << " iterations, cost " << b.cost;
    EXPECT_NEAR(a.cost, b.cost, 1e-6 * std::max(1.0, std::abs(b.cost))) << "problem " << k;
    EXPECT_NE(a.active_bounds, 0u) << "problem " << k;
  }
  EXPECT_GE(bounded, 20) << "the random set should mostly exercise the bounded case";
  EXPECT_GT(with_contact, 0);
}

// MpcConfig{} is what deploy/config/controller.yaml configures: a test or tool that builds the
// solver from defaults runs the shipped controller.
TEST(Mpc, DefaultConfigEqualsTheDeployedConfig) {
  const ControllerConfig deployed = load_controller_config(resolve_config("controller.yaml"));
  const MpcConfig d;
  EXPECT_EQ(d.dt, deployed.mpc.dt);
  EXPECT_EQ(d.epsilon, deployed.mpc.epsilon);
  EXPECT_EQ(d.r, deployed.mpc.r);
  EXPECT_EQ(d.max_horizon, deployed.mpc.max_horizon);
  EXPECT_EQ(d.slack_weight, deployed.mpc.slack_weight);
  EXPECT_EQ(d.ipopt_max_iter, deployed.mpc.ipopt_max_iter);
  EXPECT_EQ(d.bound_tolerance, deployed.mpc.bound_tolerance);
  EXPECT_EQ(d.bounds_all_steps, deployed.mpc.bounds_all_steps);
  EXPECT_EQ(d.dual_max_iterations, deployed.mpc.dual_max_iterations);
}

// The QP's schedule: the first sample of a step, then every qp_period_ticks-th sample counted
// from the step's first sample by time. A lane that missed a sample solves on the next one it
// takes and then on the same samples as a lane that missed none (counting the samples taken,
// one missed sample put the two lanes' QPs on different samples for the rest of the step, and
// their answers apart: docs/operations.md "A receive path per core").
TEST(Mpc, TheQpRunsOnTheSameSamplesWhicheverSamplesALaneMissed) {
  const ControllerConfig config = load_controller_config(resolve_config("controller.yaml"));
  ASSERT_EQ(config.qp_period_ticks, 5);
  const CanonicalState walking = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking").state;
  const double t0 = 12.345;
  const StepStart start = WalkingController::step_start_of(robot(), t0, walking.q);
  const GaitPlan plan = nominal_plan(walking.q, walking.qd);
  auto solved_on = [&](const std::set<int>& missed) {
    MpcStage stage(robot(), config);
    std::set<int> solved;
    for (int k = 0; k <= 30; ++k) {
      if (missed.count(k)) continue;
      if (stage.update(t0 + k * config.tick_s, 3, walking.q, walking.qd, plan, start, t0).solved) solved.insert(k);
    }
    return solved;
  };
  const std::set<int> every{0, 5, 10, 15, 20, 25, 30};
  EXPECT_EQ(solved_on({}), every);
  EXPECT_EQ(solved_on({7}), every) << "a sample between two solves";
  EXPECT_EQ(solved_on({5}), (std::set<int>{0, 6, 10, 15, 20, 25, 30})) << "the solve's own sample: the next one, then in step";
  EXPECT_EQ(solved_on({0, 1}), (std::set<int>{2, 5, 10, 15, 20, 25, 30})) << "the step's first samples";
  EXPECT_EQ(solved_on({11, 12, 13, 14, 15, 16}), (std::set<int>{0, 5, 10, 17, 20, 25, 30}));
}
