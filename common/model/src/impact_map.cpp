#include "pivot/model/impact_map.hpp"

namespace pivot {
namespace {

constexpr int kFloatingDof = kNumQ + BipedModel::kFloatingOffset;

Eigen::VectorXd embed(const Eigen::VectorXd& x) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(kFloatingDof);
  e.tail(kNumQ) = x;
  return e;
}

}  // namespace

ImpactResult impact(const BipedModel& model, const StanceFrame& frame, const Eigen::VectorXd& q_minus, const Eigen::VectorXd& qd_minus) {
  const SerialChain& chain = model.floating_chain();
  const int off = BipedModel::kFloatingOffset;
  const int swing_tibia = BipedModel::kLinkJoint[kSwingTibia] + off;
  const Eigen::VectorXd qe = embed(q_minus);
  const Eigen::VectorXd ve = embed(qd_minus);
  const ChainPose<double> pose = chain_pose<double>(chain, qe);
  const Eigen::MatrixXd Me = chain_mass_matrix<double>(chain, pose);

  // Constraints at the new pivot: foot velocity [PA eq. 3] and the angular velocity of the new stance
  // tibia about n = x' x y_t, the axis the pivot blocks (x' horizontal, perpendicular to y_t).
  const Eigen::Vector3d foot = chain_point(pose, swing_tibia, model.swing_foot_local());
  const Eigen::Matrix<double, 6, Eigen::Dynamic> J6 = chain_jacobian<double>(chain, pose, swing_tibia, foot);
  const Eigen::Vector3d y_t = pose.R[swing_tibia] * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x_new = y_t.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d n = x_new.cross(y_t).normalized();
  Eigen::MatrixXd J(4, kFloatingDof);
  J.topRows(3) = J6.topRows(3);
  J.row(3) = n.transpose() * J6.bottomRows(3);

  const Eigen::LDLT<Eigen::MatrixXd> Mldlt(Me);
  const Eigen::MatrixXd MiJt = Mldlt.solve(J.transpose());
  const Eigen::MatrixXd JMiJt = J * MiJt;
  const Eigen::VectorXd Lambda = -JMiJt.ldlt().solve(J * ve);  // impulses
  const Eigen::VectorXd ve_plus = ve + MiJt * Lambda;

  // World bodies after impact, then relabel in the frame at the new pivot.
  const ChainVelocity<double> vel = chain_velocity<double>(chain, pose, ve_plus);
  const RobotBodies bodies = bodies_from_links(frame, model.links_of(pose, off), model.twists_of(vel, off));
  ImpactResult r;
  r.frame = frame_at_foot(model, bodies, other(frame.stance));
  const CanonicalState s = state_from_bodies(r.frame, bodies);
  r.q = s.q;
  r.qd = s.qd;
  r.impulse = frame.vector_to_world(Lambda.head<3>());
  r.trailing_foot_velocity = foot_velocity(model, bodies, frame.stance);
  return r;
}

Eigen::MatrixXd impact_matrix(const BipedModel& model, const StanceFrame& frame, const Eigen::VectorXd& q_minus) {
  Eigen::MatrixXd D(kNumQ, kNumQ);
  for (int j = 0; j < kNumQ; ++j) D.col(j) = impact(model, frame, q_minus, Eigen::VectorXd::Unit(kNumQ, j)).qd;
  return D;
}

Relabeled relabel(const BipedModel& model, const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const RobotBodies bodies = bodies_from_state(model, frame, q, qd);
  Relabeled r;
  r.frame = frame_at_foot(model, bodies, other(frame.stance));
  r.state = state_from_bodies(r.frame, bodies);
  return r;
}

}  // namespace pivot
