// Physics cross-checks of the analytic model against the ODE plant: joint accelerations,
// the momentum rate of [PA eq. 2], the impact map of [PA eq. 4] and conservation [PA eq. 5].
#include <gtest/gtest.h>

#include <cstdio>

#include "pivot/model/impact_map.hpp"
#include "pivot/plant/ode_plant.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {

// ODE resolves joint constraints at the velocity level without the J-dot v term, so a single
// step from a freshly placed state misses the centripetal constraint forces (a dt-independent
// 0.5-3 % error in qdd, measured). After a few dozen steps its constraint stabilisation has
// settled and a central difference of qd is the true acceleration.
constexpr double kFdStep = 1e-5;
constexpr int kSettleSteps = 40;

StanceFrame frame_of(Leg stance, double heading) {
  StanceFrame f;
  f.stance = stance;
  f.heading = heading;
  f.origin = Eigen::Vector3d(0.5, 0.1, 0);
  return f;
}

Eigen::Vector3d momentum_about(const RobotBodies& b, const Eigen::Vector3d& point) {
  const RobotParameters& p = robot().params();
  const LinkInertia li[kNumLinks] = {p.torso(), p.femur(), p.tibia(), p.femur(), p.tibia()};
  Eigen::Vector3d L = Eigen::Vector3d::Zero();
  for (int l = 0; l < kNumLinks; ++l)
    L += (b[l].p - point).cross(li[l].mass * b[l].v) + b[l].R * li[l].inertia * b[l].R.transpose() * b[l].w;
  return L;
}

}  // namespace

TEST(OdeVsModel, JointAccelerationsAgreeWithinOnePercent) {
  std::mt19937 rng(21);
  OdePlant plant(robot(), PlantConfig{});
  double worst = 0, worst_force = 0, worst_one_step = 0;
  int k = 0;
  for (Leg stance : {Leg::Right, Leg::Left})
    for (int trial = 0; trial < 10; ++trial, ++k) {
      const Eigen::VectorXd q = test::random_posture(rng), qd = test::random_velocity(rng);
      const JointVector u = test::random_velocity(rng, 50.0).head(6);
      const JointVector u_phys = physical_from_actuated(u, stance);
      const StanceFrame f = frame_of(stance, 0.3 * trial);
      plant.reset(f, q, qd);
      {  // one step from the placed state, for the record
        const CanonicalState s0 = plant.state();
        plant.step(u_phys, kFdStep);
        const Eigen::VectorXd a = (plant.state().qd - s0.qd) / kFdStep;
        const Eigen::VectorXd am = robot().forward_dynamics<double>(s0.q, s0.qd, u);
        worst_one_step = std::max(worst_one_step, (a - am).norm() / am.norm());
      }
      for (int i = 1; i < kSettleSteps; ++i) plant.step(u_phys, kFdStep);
      const CanonicalState sa = plant.state();
      plant.step(u_phys, kFdStep);
      const CanonicalState sb = plant.state();
      const Eigen::Vector3d force_b = plant.pivot_force();
      plant.step(u_phys, kFdStep);
      const CanonicalState sc = plant.state();
      ASSERT_FALSE(plant.fallen()) << plant.fall_reason();
      const Eigen::VectorXd a_ode = (sc.qd - sa.qd) / (2 * kFdStep);
      const Eigen::VectorXd a_model = robot().forward_dynamics<double>(sb.q, sb.qd, u);
      const double err = (a_ode - a_model).norm() / a_model.norm();
      EXPECT_LT(err, 0.01) << "trial " << k << "\node   " << a_ode.transpose() << "\nmodel " << a_model.transpose();
      worst = std::max(worst, err);
      // Ground reaction at the pivot (ODE joint feedback, mid-step) against the model's RNEA.
      const Eigen::Vector3d f_model = f.vector_to_world(robot().pivot_force<double>(sb.q, sb.qd, a_model));
      const double ferr = (force_b - f_model).norm() / f_model.norm();
      EXPECT_LT(ferr, 0.01);
      worst_force = std::max(worst_force, ferr);
    }
  std::printf("[ measured ] qdd relative error: settled %.2e (one step from placement %.2e); pivot force %.2e\n", worst, worst_one_step,
              worst_force);
}

TEST(OdeVsModel, MomentumRateIsEquationTwoAlongATrajectory) {
  // Arbitrary torques (PD plus sinusoids) from a crouched pose at rest; L from the model at each ODE
  // state, differentiated by central differences, against (-m g y_c, m g x_c).
  const double m = robot().total_mass(), g = robot().params().gravity;
  PlantConfig cfg;
  cfg.physics_rate_hz = 10000;
  OdePlant plant(robot(), cfg);
  Eigen::VectorXd q(kNumQ);
  q << 0.03, 0.1, -0.5, 0.4, -0.03, 0.02, -0.2, 1.2;  // swing foot well above the ground
  plant.reset(frame_of(Leg::Left, 0.2), q, Eigen::VectorXd::Zero(kNumQ));
  std::vector<Eigen::Vector3d> L, rc;
  std::vector<double> q1;
  const double dt = cfg.dt();
  for (int i = 0; i < 3000 && !plant.fallen(); ++i) {
    const CanonicalState s = plant.state();
    L.push_back(robot().angular_momentum<double>(s.q, s.qd));
    rc.push_back(robot().com<double>(s.q));
    q1.push_back(s.q(0));
    // A joint PD around the start pose (keeps the swing foot up) plus sinusoids.
    JointVector u;
    const double t = i * dt;
    for (int j = 0; j < 6; ++j)
      u(j) = -200 * (s.q(j + 2) - q(j + 2)) - 20 * s.qd(j + 2) + 30 * std::sin(2 * M_PI * (1.5 + 0.4 * j) * t + j);
    const StepEvents ev = plant.step(physical_from_actuated(u, Leg::Left));
    ASSERT_FALSE(ev.impact) << "the test trajectory must stay in one stance phase";
  }
  ASSERT_GT(L.size(), 2000u) << "fell too early: " << plant.fall_reason();
  double se_x = 0, se_y = 0, ss_x = 0, ss_y = 0, se_exact = 0;
  for (std::size_t i = 1; i + 1 < L.size(); ++i) {
    const Eigen::Vector3d Ld = (L[i + 1] - L[i - 1]) / (2 * dt);
    const double rx = -m * g * rc[i].y(), ry = m * g * rc[i].x();
    se_x += std::pow(Ld.x() - rx, 2);
    ss_x += rx * rx;
    se_y += std::pow(Ld.y() - ry, 2);
    ss_y += ry * ry;
    // Exact along the second pivot axis a2 = Rx(q1) e_y.
    const Eigen::Vector3d a2(0, std::cos(q1[i]), std::sin(q1[i]));
    se_exact += std::pow(Ld.dot(a2) - ry * std::cos(q1[i]), 2);
  }
  const double ex = std::sqrt(se_x / ss_x), ey = std::sqrt(se_y / ss_y), ea = std::sqrt(se_exact / ss_y);
  std::printf("[ measured ] eq. (2) RMS relative error over %zu samples: L_x %.2e, L_y %.2e (along a2: %.2e)\n", L.size(), ex, ey, ea);
  EXPECT_LT(ex, 0.01);
  EXPECT_LT(ey, 0.01);
  EXPECT_LT(ea, 0.01);
}

TEST(OdeVsModel, ImpactConservesMomentumAndMatchesTheImpactMap) {
  // Pre-impact states: the swing foot 8 mm above the ground ahead (above the plant's lift
  // height, so it counts as lifted), moving down.
  PostImpactTargets t;
  t.com = Eigen::Vector3d(0.19, 0.09, 0.69);
  t.momentum_per_mass = Eigen::Vector2d(-0.2, 0.75);
  t.com_vertical_velocity = -0.13;
  t.swing_foot = Eigen::Vector3d(0.38, 0.21, 0.008);
  t.swing_foot_velocity = Eigen::Vector3d(0.1, 0.0, -0.4);
  t.guess << 0.0, 0.3, -0.4, 0.1, 0.0, 0.0, -0.5, 0.3;
  const CanonicalState pre = solve_post_impact_state(robot(), t).state;
  OdePlant plant(robot(), PlantConfig{});
  double worst_qd = 0, worst_L = 0;
  for (Leg stance : {Leg::Right, Leg::Left}) {
    plant.reset(frame_of(stance, -0.4), pre.q, pre.qd);
    bool hit = false;
    for (int i = 0; i < 50 && !hit; ++i) hit = plant.step(JointVector::Zero()).impact;
    ASSERT_TRUE(hit) << "no impact: " << plant.fall_reason();
    const OdePlant::ImpactRecord& r = plant.last_impact();
    EXPECT_EQ(r.frame_plus.stance, other(stance));
    // [PA eq. 4]: ODE's post-impact qd against Delta(q-) qd-.
    const ImpactResult model = impact(robot(), r.frame_minus, r.minus.q, r.minus.qd);
    const double e_qd = (r.plus.qd - model.qd).norm() / model.qd.norm();
    EXPECT_LT(e_qd, 0.02) << "ode   " << r.plus.qd.transpose() << "\nmodel " << model.qd.transpose();
    EXPECT_LT((r.plus.q - model.q).norm(), 1e-4);
    // [PA eq. 5]: angular momentum about the impact point, x and y of the new stance frame.
    const Eigen::Vector3d Lm = r.frame_plus.pseudo_from_world(momentum_about(r.bodies_minus, r.frame_plus.origin));
    const Eigen::Vector3d Lp = r.frame_plus.pseudo_from_world(momentum_about(r.bodies_plus, r.frame_plus.origin));
    const double e_L = (Lp - Lm).head<2>().norm() / Lm.head<2>().norm();
    EXPECT_LT(e_L, 0.01) << "L- " << Lm.transpose() << "  L+ " << Lp.transpose();
    worst_qd = std::max(worst_qd, e_qd);
    worst_L = std::max(worst_L, e_L);
    // The new pivot holds: the new stance foot is at rest after the impulse, up to ODE's
    // constraint compliance (CFM / substep * impulse = 1e-10 / 1e-5 * ~5 N s = 5e-5 m/s).
    EXPECT_LT(foot_velocity(robot(), r.bodies_plus, other(stance)).norm(), 2e-4);
  }
  std::printf("[ measured ] impact: qd+ relative error %.2e, (L_x, L_y) about the impact point %.2e\n", worst_qd, worst_L);
}
