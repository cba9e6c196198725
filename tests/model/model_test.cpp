// The rigid-body model: structure of M(q), kinematics against hand-computed poses, the torso
// outputs of [PA eq. 19], coordinate round trips, AutoDiff, relabeling and the impact map [PA eq. 4] [PA eq. 5].
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include "pivot/model/impact_map.hpp"
#include "pivot/model/joint_map.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {
const Eigen::VectorXd zero8 = Eigen::VectorXd::Zero(kNumQ);

StanceFrame frame_of(Leg stance, double heading, Eigen::Vector3d origin = Eigen::Vector3d(0.3, -0.2, 0.0)) {
  StanceFrame f;
  f.stance = stance;
  f.heading = heading;
  f.origin = origin;
  return f;
}
}  // namespace

TEST(Model, TotalMassIsThePapers) { EXPECT_NEAR(robot().total_mass(), 67.7, 1e-12); }

TEST(Model, MassMatrixSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  for (int k = 0; k < 50; ++k) {
    const Eigen::MatrixXd M = robot().mass_matrix<double>(test::random_posture(rng, 0.6));
    EXPECT_LT((M - M.transpose()).norm(), 1e-12);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 1e-4);
  }
}

TEST(Model, MassMatrixGivesKineticEnergy) {
  // 1/2 qd' M qd equals the sum of link kinetic energies from the link twists.
  std::mt19937 rng(2);
  const RobotParameters& p = robot().params();
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = test::random_posture(rng), qd = test::random_velocity(rng);
    const auto poses = robot().link_poses<double>(q);
    const auto tw = robot().link_twists<double>(q, qd);
    const LinkInertia li[kNumLinks] = {p.tibia(), p.femur(), p.torso(), p.femur(), p.tibia()};
    double T = 0;
    for (int l = 0; l < kNumLinks; ++l) {
      const Eigen::Matrix3d Iw = poses.R[l] * li[l].inertia * poses.R[l].transpose();
      T += 0.5 * li[l].mass * tw.v_com[l].squaredNorm() + 0.5 * tw.omega[l].dot(Iw * tw.omega[l]);
    }
    EXPECT_NEAR(0.5 * qd.dot(robot().mass_matrix<double>(q) * qd), T, 1e-10 * std::max(1.0, T));
  }
}

TEST(Model, KinematicsAtZero) {
  // Straight legs, upright: stance foot at the origin, hips 0.8 m up, right hip at y = 0.
  const RobotParameters& p = robot().params();
  const Eigen::Vector3d foot = robot().swing_foot<double>(zero8);
  EXPECT_TRUE(foot.isApprox(Eigen::Vector3d(0, 2 * p.hip_half_width, 0), 1e-12)) << foot.transpose();
  const double zc =
      (p.torso_mass * (0.8 + p.torso_com_height) + 2 * p.femur_mass * (0.8 - p.femur_com) + 2 * p.tibia_mass * (0.4 - p.tibia_com)) /
      robot().total_mass();
  const Eigen::Vector3d c = robot().com<double>(zero8);
  EXPECT_NEAR(c.x(), 0, 1e-12);
  EXPECT_NEAR(c.y(), p.hip_half_width, 1e-12);
  EXPECT_NEAR(c.z(), zc, 1e-12);
}

TEST(Model, KinematicsHandComputedPoses) {
  // Stance tibia pitched by a about y: knee at 0.4 (sin a, 0, cos a); with the knee bent by b
  // the hip is at knee + 0.4 (sin(a+b), 0, cos(a+b)); torso pitched back to upright.
  const double a = 0.2, b = -0.5, c = 0.3;  // q2, q3, swing hip pitch q7
  Eigen::VectorXd q = zero8;
  q(1) = a;
  q(2) = b;
  q(3) = -(a + b);
  q(6) = c;
  const Eigen::Vector3d knee(0.4 * std::sin(a), 0, 0.4 * std::cos(a));
  const Eigen::Vector3d hip = knee + 0.4 * Eigen::Vector3d(std::sin(a + b), 0, std::cos(a + b));
  // Swing leg: the femur pitched by c hangs from the swing hip (0.2 m to the left).
  const Eigen::Vector3d swing_hip = hip + Eigen::Vector3d(0, 0.2, 0);
  const Eigen::Vector3d swing_foot = swing_hip + 0.8 * Eigen::Vector3d(-std::sin(c), 0, -std::cos(c));
  EXPECT_TRUE(robot().swing_foot<double>(q).isApprox(swing_foot, 1e-12));
  const auto poses = robot().link_poses<double>(q);
  EXPECT_TRUE(poses.R[kTorso].isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_TRUE(poses.com[kTorso].isApprox(hip + Eigen::Vector3d(0, 0.1, 0.2), 1e-12));
  // Roll of the stance tibia by r about x: knee at 0.4 (0, -sin r, cos r).
  Eigen::VectorXd qr = zero8;
  qr(0) = 0.1;
  EXPECT_TRUE(robot().link_poses<double>(qr).com[kStanceTibia].isApprox(0.22 * Eigen::Vector3d(0, -std::sin(0.1), std::cos(0.1)), 1e-12));
}

TEST(Model, TorsoOutputsAreExactWithoutRollOrWithoutPitch) {
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q = test::random_posture(rng);
    Eigen::VectorXd q_pitch = q;  // no roll: q1 = q5 = 0 -> torso = Ry(theta_y)
    q_pitch(0) = q_pitch(4) = 0;
    EXPECT_TRUE(robot().link_poses<double>(q_pitch).R[kTorso].isApprox(rot_y(BipedModel::theta_y<double>(q_pitch)), 1e-12));
    Eigen::VectorXd q_roll = q;  // no pitch: q2 + q3 + q4 = 0 -> torso = Rx(theta_x)
    q_roll(3) = -(q(1) + q(2));
    EXPECT_TRUE(robot().link_poses<double>(q_roll).R[kTorso].isApprox(rot_x(BipedModel::theta_x<double>(q_roll)), 1e-12));
  }
}

TEST(Model, TorsoOutputsDeviationElsewhere) {
  // Documented in docs/robot.md: with roll and pitch together, R_T = Rx(q1) Ry(theta_y) Rx(q5)
  // differs from Rx(theta_x) Ry(theta_y) by Ry(-theta_y) Rx(-q5) Ry(theta_y) Rx(q5), a rotation of
  // angle |q5 theta_y| to first order (and yaw of the torso appears).
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  double worst_ratio = 0;
  for (int k = 0; k < 1000; ++k) {
    Eigen::VectorXd q = zero8;
    for (int i = 0; i < 5; ++i) q(i) = u(rng);
    const Eigen::Matrix3d R = robot().link_poses<double>(q).R[kTorso];
    const Eigen::Matrix3d Rp = rot_x(BipedModel::theta_x<double>(q)) * rot_y(BipedModel::theta_y<double>(q));
    const double angle = Eigen::AngleAxisd(Rp.transpose() * R).angle();
    const double bound = std::abs(q(4) * BipedModel::theta_y<double>(q));
    worst_ratio = std::max(worst_ratio, angle / std::max(bound, 1e-12));
  }
  EXPECT_LT(worst_ratio, 1.05);
}

TEST(Model, CanonicalStateRoundTripsThroughWorldBodies) {
  std::mt19937 rng(5);
  for (Leg stance : {Leg::Right, Leg::Left})
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = test::random_posture(rng, 0.5), qd = test::random_velocity(rng, 2.0);
      const StanceFrame f = frame_of(stance, 0.7 * k - 3);
      const CanonicalState s = state_from_bodies(f, bodies_from_state(robot(), f, q, qd));
      EXPECT_LT((s.q - q).norm(), 1e-12);
      EXPECT_LT((s.qd - qd).norm(), 1e-12);
    }
}

TEST(Model, LeftStanceIsTheMirrorImage) {
  std::mt19937 rng(6);
  const Eigen::VectorXd q = test::random_posture(rng), qd = test::random_velocity(rng);
  const RobotBodies r = bodies_from_state(robot(), frame_of(Leg::Right, 0, Eigen::Vector3d::Zero()), q, qd);
  const RobotBodies l = bodies_from_state(robot(), frame_of(Leg::Left, 0, Eigen::Vector3d::Zero()), q, qd);
  const Eigen::Matrix3d S = Eigen::Vector3d(1, -1, 1).asDiagonal();
  // Right tibia of right stance mirrors onto the left tibia of left stance, and so on.
  const int pairs[kNumLinks][2] = {{kPhysTorso, kPhysTorso},
                                   {kPhysRightFemur, kPhysLeftFemur},
                                   {kPhysRightTibia, kPhysLeftTibia},
                                   {kPhysLeftFemur, kPhysRightFemur},
                                   {kPhysLeftTibia, kPhysRightTibia}};
  for (const auto& pr : pairs) {
    EXPECT_TRUE(l[pr[1]].p.isApprox(S * r[pr[0]].p, 1e-12));
    EXPECT_TRUE(l[pr[1]].v.isApprox(S * r[pr[0]].v, 1e-12));
    EXPECT_TRUE(l[pr[1]].R.isApprox(S * r[pr[0]].R * S, 1e-12));
  }
}

TEST(Model, JointReadingsMatchTheJointMap) {
  std::mt19937 rng(7);
  for (Leg stance : {Leg::Right, Leg::Left}) {
    const Eigen::VectorXd q = test::random_posture(rng), qd = test::random_velocity(rng);
    const JointReadings j = joint_readings(bodies_from_state(robot(), frame_of(stance, 0.4), q, qd));
    EXPECT_LT((actuated_from_physical(j.position, stance) - q.tail(6)).norm(), 1e-12);
    EXPECT_LT((actuated_from_physical(j.velocity, stance) - qd.tail(6)).norm(), 1e-12);
    const auto P = joint_permutation(stance);
    EXPECT_TRUE((P * P.transpose()).isIdentity(1e-15));
  }
}

TEST(Model, AutoDiffJacobianMatchesFiniteDifferences) {
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  std::mt19937 rng(8);
  const Eigen::VectorXd q = test::random_posture(rng);
  VecX<AD> qa(kNumQ);
  for (int i = 0; i < kNumQ; ++i) qa(i) = AD(q(i), kNumQ, i);
  const Vec3<AD> c = robot().com<AD>(qa);
  const double h = 1e-6;
  for (int j = 0; j < kNumQ; ++j) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(kNumQ, j) * h;
    const Eigen::Vector3d fd = (robot().com<double>(q + e) - robot().com<double>(q - e)) / (2 * h);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(c(r).derivatives()(j), fd(r), 1e-8);
  }
}

TEST(Model, AngularMomentumRateIsEquationTwo) {
  // In the model itself: dL/dt along qdd = M^-1(Bu - h) equals (-m g y_c, m g x_c) up to the
  // pivot's yaw-blocking moment, which acts about n = (0, -sin q1, cos q1) (zero x component).
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  std::mt19937 rng(9);
  const double m = robot().total_mass(), g = robot().params().gravity;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = test::random_posture(rng), qd = test::random_velocity(rng);
    const Eigen::VectorXd u = test::random_velocity(rng, 50.0).head(6);
    const Eigen::VectorXd qdd = robot().forward_dynamics<double>(q, qd, u);
    // d/dt L(q, qd) by the chain rule with AutoDiff over (q, qd).
    VecX<AD> qa(kNumQ), qda(kNumQ);
    for (int i = 0; i < kNumQ; ++i) {
      qa(i) = AD(q(i), 2 * kNumQ, i);
      qda(i) = AD(qd(i), 2 * kNumQ, kNumQ + i);
    }
    const Vec3<AD> L = robot().angular_momentum<AD>(qa, qda);
    Eigen::VectorXd x_dot(2 * kNumQ);
    x_dot << qd, qdd;
    const Eigen::Vector3d c = robot().com<double>(q);
    Eigen::Vector3d L_dot;
    for (int r = 0; r < 3; ++r) L_dot(r) = L(r).derivatives().dot(x_dot);
    // Exact balance: dL/dt = r_c x (-m g z) + pivot moment. The pivot moment acts about
    // n = (0, -sin q1, cos q1), orthogonal to both unactuated axes e_x and a2 = Rx(q1) e_y.
    const Eigen::Vector3d a2(0, std::cos(q(0)), std::sin(q(0)));
    EXPECT_NEAR(L_dot.x(), -m * g * c.y(), 1e-9 * m * g);
    EXPECT_NEAR(L_dot.dot(a2), m * g * c.x() * std::cos(q(0)), 1e-9 * m * g);
  }
}

TEST(Relabel, IsAnInvolutionOnConfigurations) {
  std::mt19937 rng(10);
  for (Leg stance : {Leg::Right, Leg::Left})
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = test::random_posture(rng, 0.4);
      const StanceFrame f = frame_of(stance, 0.3 * k);
      const Relabeled once = relabel(robot(), f, q, zero8);
      EXPECT_EQ(once.frame.stance, other(stance));
      const Relabeled twice = relabel(robot(), once.frame, once.state.q, zero8);
      EXPECT_LT((twice.state.q - q).norm(), 1e-12);
      EXPECT_EQ(twice.frame.stance, stance);
      EXPECT_NEAR(std::remainder(twice.frame.heading - f.heading, 2 * M_PI), 0, 1e-12);
      EXPECT_LT((twice.frame.origin - f.origin).norm(), 1e-12);
      // The new stance foot is at the new origin, the old one where the swing foot was.
      EXPECT_LT((once.frame.point_to_world(robot().swing_foot<double>(once.state.q)) - f.origin).norm(), 1e-12);
    }
}

TEST(Relabel, IsAnInvolutionOnDoubleSupportVelocities) {
  // Velocities that keep both feet pinned (no slip, no twist) relabel back exactly.
  std::mt19937 rng(11);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = test::random_posture(rng, 0.3);
    const StanceFrame f = frame_of(Leg::Right, 0.2);
    const ChainPose<double> p = robot().pose<double>(q);
    const int st = BipedModel::kLinkJoint[kSwingTibia];
    const Eigen::Vector3d foot = chain_point(p, st, robot().swing_foot_local());
    const auto J6 = chain_jacobian<double>(robot().pinned_chain(), p, st, foot);
    const Eigen::Vector3d yt = p.R[st] * Eigen::Vector3d::UnitY();
    const Eigen::Vector3d n = yt.cross(Eigen::Vector3d::UnitZ()).normalized().cross(yt).normalized();
    Eigen::MatrixXd J(4, kNumQ);
    J.topRows(3) = J6.topRows(3);
    J.row(3) = n.transpose() * J6.bottomRows(3);
    const Eigen::MatrixXd N = J.fullPivLu().kernel();
    const Eigen::VectorXd qd = N * test::random_velocity(rng).head(N.cols());
    const Relabeled once = relabel(robot(), f, q, qd);
    const Relabeled twice = relabel(robot(), once.frame, once.state.q, once.state.qd);
    EXPECT_LT((twice.state.qd - qd).norm(), 1e-10);
  }
}

TEST(Impact, NewPivotAtRestAndMomentumAboutImpactPointConserved) {
  std::mt19937 rng(12);
  const double m = robot().total_mass();
  for (Leg stance : {Leg::Right, Leg::Left})
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = test::random_posture(rng, 0.3), qd = test::random_velocity(rng);
      const StanceFrame f = frame_of(stance, 0.1 * k);
      const ImpactResult r = impact(robot(), f, q, qd);
      // The new stance foot is at rest: (q+, qd+) is a pinned state of the new frame.
      const RobotBodies after = bodies_from_state(robot(), r.frame, r.q, r.qd);
      const RobotBodies before = bodies_from_state(robot(), f, q, qd);
      EXPECT_LT((state_from_bodies(r.frame, after).qd - r.qd).norm(), 1e-10);
      EXPECT_LT(foot_velocity(robot(), after, other(stance)).norm(), 1e-12);
      // [PA eq. 5]: angular momentum about the impact point, x and y components of the new frame.
      auto momentum_about = [&](const RobotBodies& b, const Eigen::Vector3d& point) {
        const RobotParameters& p = robot().params();
        const LinkInertia li[kNumLinks] = {p.torso(), p.femur(), p.tibia(), p.femur(), p.tibia()};
        Eigen::Vector3d L = Eigen::Vector3d::Zero();
        for (int l = 0; l < kNumLinks; ++l)
          L += (b[l].p - point).cross(li[l].mass * b[l].v) + b[l].R * li[l].inertia * b[l].R.transpose() * b[l].w;
        return L;
      };
      const Eigen::Vector3d Lm = r.frame.pseudo_from_world(momentum_about(before, r.frame.origin));
      const Eigen::Vector3d Lp = r.frame.pseudo_from_world(momentum_about(after, r.frame.origin));
      // The impulse is a force at the point plus a yaw-blocking moment about n = x' x a2, so
      // L is conserved exactly along x' and along the new tibia axis a2 = Rx(q1+) e_y.
      const Eigen::Vector3d a2(0, std::cos(r.q(0)), std::sin(r.q(0)));
      EXPECT_NEAR(Lp.x(), Lm.x(), 1e-10 * m);
      EXPECT_NEAR(Lp.dot(a2), Lm.dot(a2), 1e-10 * m);
      // And (q+, qd+) gives the same L through the model's [PA eq. 1].
      EXPECT_LT((robot().angular_momentum<double>(r.q, r.qd) - Lp).norm(), 1e-10 * m);
      // Delta is linear in qd-.
      const Eigen::MatrixXd D = impact_matrix(robot(), f, q);
      EXPECT_LT((D * qd - r.qd).norm(), 1e-10);
    }
}
