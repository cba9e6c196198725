#include "pivot/model/body_states.hpp"

#include <cmath>

namespace pivot {
namespace {

const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
const Eigen::Vector3d ey = Eigen::Vector3d::UnitY();

// Angles of R = Rx(a) Ry(b).
void angles_xy(const Eigen::Matrix3d& R, double& a, double& b) {
  a = std::atan2(R(2, 1), R(1, 1));
  b = std::atan2(R(0, 2), R(0, 0));
}
// Angle of R = Ry(b).
double angle_y(const Eigen::Matrix3d& R) { return std::atan2(R(0, 2), R(0, 0)); }

}  // namespace

const char* physical_link_name(int link) {
  static const char* names[] = {"torso", "right_femur", "right_tibia", "left_femur", "left_tibia"};
  return (link >= 0 && link < kNumLinks) ? names[link] : "?";
}

int physical_link(int canonical_link, Leg stance) {
  const bool right = stance == Leg::Right;
  switch (canonical_link) {
    case kStanceTibia: return right ? kPhysRightTibia : kPhysLeftTibia;
    case kStanceFemur: return right ? kPhysRightFemur : kPhysLeftFemur;
    case kTorso: return kPhysTorso;
    case kSwingFemur: return right ? kPhysLeftFemur : kPhysRightFemur;
    default: return right ? kPhysLeftTibia : kPhysRightTibia;
  }
}

RobotBodies bodies_from_links(const StanceFrame& frame, const LinkPoses<double>& poses, const LinkTwists<double>& twists) {
  RobotBodies out;
  for (int l = 0; l < kNumLinks; ++l) {
    BodyState& b = out[physical_link(l, frame.stance)];
    b.R = frame.rotation_to_world(poses.R[l]);
    b.p = frame.point_to_world(poses.com[l]);
    b.v = frame.vector_to_world(twists.v_com[l]);
    b.w = frame.pseudo_to_world(twists.omega[l]);
  }
  return out;
}

RobotBodies bodies_from_state(const BipedModel& model, const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  return bodies_from_links(frame, model.link_poses<double>(q), model.link_twists<double>(q, qd));
}

CanonicalState state_from_bodies(const StanceFrame& frame, const RobotBodies& bodies) {
  std::array<Eigen::Matrix3d, kNumLinks> R;
  std::array<Eigen::Vector3d, kNumLinks> w;
  for (int l = 0; l < kNumLinks; ++l) {
    const BodyState& b = bodies[physical_link(l, frame.stance)];
    R[l] = frame.rotation_from_world(b.R);
    w[l] = frame.pseudo_from_world(b.w);
  }
  CanonicalState s;
  Eigen::VectorXd& q = s.q;
  Eigen::VectorXd& qd = s.qd;
  // Angles: R_t = Rx(q1)Ry(q2); R_f = R_t Ry(q3); R_T = R_f Ry(q4)Rx(q5);
  //         R_sf = R_T Rx(q6)Ry(q7); R_st = R_sf Ry(q8).
  angles_xy(R[kStanceTibia], q(0), q(1));
  q(2) = angle_y(R[kStanceTibia].transpose() * R[kStanceFemur]);
  const Eigen::Matrix3d hip = R[kStanceFemur].transpose() * R[kTorso];  // Ry(q4) Rx(q5)
  q(3) = std::atan2(-hip(2, 0), hip(0, 0));
  q(4) = std::atan2(-hip(1, 2), hip(1, 1));
  angles_xy(R[kTorso].transpose() * R[kSwingFemur], q(5), q(6));
  q(7) = angle_y(R[kSwingFemur].transpose() * R[kSwingTibia]);
  // Rates: relative angular velocities projected on the (mutually orthogonal) joint axes.
  qd(0) = w[kStanceTibia].dot(ex);
  qd(1) = w[kStanceTibia].dot(Eigen::AngleAxisd(q(0), ex) * ey);
  qd(2) = (w[kStanceFemur] - w[kStanceTibia]).dot(R[kStanceTibia] * ey);
  const Eigen::Vector3d w_hip = w[kTorso] - w[kStanceFemur];
  qd(3) = w_hip.dot(R[kStanceFemur] * ey);
  qd(4) = w_hip.dot(R[kTorso] * ex);
  const Eigen::Vector3d w_swing_hip = w[kSwingFemur] - w[kTorso];
  qd(5) = w_swing_hip.dot(R[kTorso] * ex);
  qd(6) = w_swing_hip.dot(R[kSwingFemur] * ey);
  qd(7) = (w[kSwingTibia] - w[kSwingFemur]).dot(R[kSwingFemur] * ey);
  return s;
}

Eigen::Vector3d foot_position(const BipedModel& model, const RobotBodies& bodies, Leg leg) {
  const RobotParameters& p = model.params();
  const BodyState& t = bodies[leg == Leg::Right ? kPhysRightTibia : kPhysLeftTibia];
  return t.p + t.R * Eigen::Vector3d(0, 0, -(p.tibia_length - p.tibia_com));
}

Eigen::Vector3d foot_velocity(const BipedModel& model, const RobotBodies& bodies, Leg leg) {
  const BodyState& t = bodies[leg == Leg::Right ? kPhysRightTibia : kPhysLeftTibia];
  return t.v + t.w.cross(foot_position(model, bodies, leg) - t.p);
}

StanceFrame frame_at_foot(const BipedModel& model, const RobotBodies& bodies, Leg leg) {
  StanceFrame f;
  f.stance = leg;
  f.origin = foot_position(model, bodies, leg);
  const Eigen::Vector3d y_tibia = bodies[leg == Leg::Right ? kPhysRightTibia : kPhysLeftTibia].R * ey;
  const Eigen::Vector3d x = y_tibia.cross(Eigen::Vector3d::UnitZ());  // horizontal, perpendicular to y_tibia
  f.heading = std::atan2(x.y(), x.x());
  return f;
}

}  // namespace pivot
