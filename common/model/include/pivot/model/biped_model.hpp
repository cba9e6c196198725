#pragma once
// The five-link 3D biped of Powell & Ames, Sec. II, in the paper's coordinates q = (q1..q8) of
// the stance frame (docs/robot.md). All functions are templated on the scalar type.
//
//   q1, q2  stance tibia rotations about the stance frame's x and y axes (unactuated pivot)
//   q3      stance knee     (tibia -> femur, about y)
//   q4, q5  stance hip      (femur -> torso: pitch about y, then roll about x)
//   q6, q7  swing hip       (torso -> femur: roll about x, then pitch about y)
//   q8      swing knee      (femur -> tibia, about y)
//
// The stance frame is canonical: the model is always a right-stance robot (swing hip at +y);
// left stance is its mirror image (StanceFrame). With this chain the torso orientation is
// R_T = Rx(q1) Ry(q2 + q3 + q4) Rx(q5), so theta_y = q2+q3+q4 is the exact torso pitch when the
// torso has no roll, and theta_x = q1+q5 the exact roll when it has no pitch.
#include <array>

#include "pivot/model/robot_parameters.hpp"
#include "pivot/model/serial_chain.hpp"

namespace pivot {

// Links in canonical order (stance frame).
enum CanonicalLink : int { kStanceTibia = 0, kStanceFemur = 1, kTorso = 2, kSwingFemur = 3, kSwingTibia = 4 };

template <class S>
struct LinkPoses {
  std::array<Mat3<S>, kNumLinks> R;    // orientation of each canonical link
  std::array<Vec3<S>, kNumLinks> com;  // COM of each link
};
template <class S>
struct LinkTwists {
  std::array<Vec3<S>, kNumLinks> omega;
  std::array<Vec3<S>, kNumLinks> v_com;
};

class BipedModel {
 public:
  explicit BipedModel(const RobotParameters& params);

  const RobotParameters& params() const { return params_; }
  double total_mass() const { return mass_; }
  // 8-joint chain rooted at the stance pivot (the paper's model) and the 12-joint chain with a
  // free base (x, y, z, yaw, then q1..q8) used for the impact map.
  const SerialChain& pinned_chain() const { return pinned_; }
  const SerialChain& floating_chain() const { return floating_; }
  // Chain joint index that carries canonical link l.
  static constexpr std::array<int, kNumLinks> kLinkJoint{1, 2, 4, 6, 7};
  static constexpr int kFloatingOffset = 4;  // floating chain joint = pinned joint + 4

  // Points in link frames.
  Eigen::Vector3d swing_foot_local() const { return {0, 0, -params_.tibia_length}; }
  Eigen::Vector3d stance_knee_local() const { return {0, 0, params_.tibia_length}; }

  template <class S>
  ChainPose<S> pose(const VecX<S>& q) const {
    return chain_pose<S>(pinned_, q);
  }
  template <class S>
  LinkPoses<S> link_poses(const VecX<S>& q) const {
    return links_of(pose(q), 0);
  }

  // Center of mass r_c relative to the pivot, stance frame.
  template <class S>
  Vec3<S> com(const VecX<S>& q) const {
    return com_of(pose(q));
  }
  template <class S>
  Vec3<S> com_velocity(const VecX<S>& q, const VecX<S>& qd) const {
    const auto p = pose(q);
    const auto v = chain_velocity<S>(pinned_, p, qd);
    Vec3<S> s = Vec3<S>::Zero();
    for (std::size_t i = 0; i < pinned_.size(); ++i) s += v.v_com[i] * S(pinned_[i].mass);
    return s / S(mass_);
  }
  // Swing-foot position r_s relative to the pivot.
  template <class S>
  Vec3<S> swing_foot(const VecX<S>& q) const {
    return chain_point(pose(q), kLinkJoint[kSwingTibia], swing_foot_local());
  }
  template <class S>
  Vec3<S> swing_foot_velocity(const VecX<S>& q, const VecX<S>& qd) const {
    const auto p = pose(q);
    const Vec3<S> r = chain_point(p, kLinkJoint[kSwingTibia], swing_foot_local());
    return (chain_jacobian<S>(pinned_, p, kLinkJoint[kSwingTibia], r) * qd).template head<3>();
  }
  // Jacobians of the COM and the swing foot (3 x 8) and their velocity-product accelerations
  // J-dot qd, so that r_ddot = J qdd + J-dot qd exactly.
  template <class S>
  Eigen::Matrix<S, 3, Eigen::Dynamic> com_jacobian(const VecX<S>& q) const {
    const auto p = pose(q);
    Eigen::Matrix<S, 3, Eigen::Dynamic> J = Eigen::Matrix<S, 3, Eigen::Dynamic>::Zero(3, kNumQ);
    for (std::size_t i = 0; i < pinned_.size(); ++i)
      if (pinned_[i].mass > 0) J += chain_jacobian<S>(pinned_, p, i, p.com[i]).template topRows<3>() * S(pinned_[i].mass / mass_);
    return J;
  }
  template <class S>
  Vec3<S> com_bias_acceleration(const VecX<S>& q, const VecX<S>& qd) const {
    const auto p = pose(q);
    const auto b = chain_bias_acceleration<S>(pinned_, p, qd);
    Vec3<S> a = Vec3<S>::Zero();
    for (std::size_t i = 0; i < pinned_.size(); ++i)
      if (pinned_[i].mass > 0) a += b.point(p, i, p.com[i]) * S(pinned_[i].mass / mass_);
    return a;
  }
  template <class S>
  Eigen::Matrix<S, 3, Eigen::Dynamic> swing_foot_jacobian(const VecX<S>& q) const {
    const auto p = pose(q);
    const std::size_t l = kLinkJoint[kSwingTibia];
    return chain_jacobian<S>(pinned_, p, l, chain_point(p, l, swing_foot_local())).template topRows<3>();
  }
  template <class S>
  Vec3<S> swing_foot_bias_acceleration(const VecX<S>& q, const VecX<S>& qd) const {
    const auto p = pose(q);
    const std::size_t l = kLinkJoint[kSwingTibia];
    return chain_bias_acceleration<S>(pinned_, p, qd).point(p, l, chain_point(p, l, swing_foot_local()));
  }
  // Angular momentum about the stance pivot, [PA eq. 1]: L = r_c x m v_c + H.
  template <class S>
  Vec3<S> angular_momentum(const VecX<S>& q, const VecX<S>& qd) const {
    const auto p = pose(q);
    const auto v = chain_velocity<S>(pinned_, p, qd);
    Vec3<S> L = Vec3<S>::Zero();
    for (std::size_t i = 0; i < pinned_.size(); ++i) {
      if (pinned_[i].mass == 0) continue;
      const Mat3<S> Iw = p.R[i] * pinned_[i].inertia.cast<S>() * p.R[i].transpose();
      L += p.com[i].cross(v.v_com[i]) * S(pinned_[i].mass) + Iw * v.omega[i];
    }
    return L;
  }
  // Torso outputs of [PA eq. 19]: theta_x = q1 + q5, theta_y = q2 + q3 + q4.
  template <class S>
  static S theta_x(const VecX<S>& q) {
    return q(0) + q(4);
  }
  template <class S>
  static S theta_y(const VecX<S>& q) {
    return q(1) + q(2) + q(3);
  }

  // M(q) qdd + h(q, qd) = B u, the stance foot pinned ([PA eq. 2] [PA eq. 3] in joint space).
  template <class S>
  MatX<S> mass_matrix(const VecX<S>& q) const {
    return chain_mass_matrix<S>(pinned_, pose(q));
  }
  template <class S>
  VecX<S> bias(const VecX<S>& q, const VecX<S>& qd) const {
    return chain_inverse_dynamics<S>(pinned_, pose(q), qd, VecX<S>::Zero(kNumQ), S(params_.gravity));
  }
  static Eigen::Matrix<double, kNumQ, kNumActuated> actuation() {
    Eigen::Matrix<double, kNumQ, kNumActuated> B = Eigen::Matrix<double, kNumQ, kNumActuated>::Zero();
    B.bottomRows<kNumActuated>().setIdentity();
    return B;
  }
  // qdd = M^-1 (B u - h).
  template <class S>
  VecX<S> forward_dynamics(const VecX<S>& q, const VecX<S>& qd, const VecX<S>& u) const {
    const auto p = pose(q);
    const MatX<S> M = chain_mass_matrix<S>(pinned_, p);
    const VecX<S> h = chain_inverse_dynamics<S>(pinned_, p, qd, VecX<S>::Zero(kNumQ), S(params_.gravity));
    VecX<S> rhs = -h;
    rhs.tail(kNumActuated) += u;
    return M.ldlt().solve(rhs);
  }
  // Ground reaction force on the stance foot (stance frame) for a given acceleration.
  template <class S>
  Vec3<S> pivot_force(const VecX<S>& q, const VecX<S>& qd, const VecX<S>& qdd) const {
    Vec3<S> f;
    chain_inverse_dynamics<S>(pinned_, pose(q), qd, qdd, S(params_.gravity), &f);
    return f;
  }

  // Canonical link poses/twists of a chain (pinned: offset 0, floating: offset 4).
  template <class S>
  LinkPoses<S> links_of(const ChainPose<S>& p, int offset) const {
    LinkPoses<S> out;
    for (int l = 0; l < kNumLinks; ++l) {
      out.R[l] = p.R[kLinkJoint[l] + offset];
      out.com[l] = p.com[kLinkJoint[l] + offset];
    }
    return out;
  }
  template <class S>
  LinkTwists<S> twists_of(const ChainVelocity<S>& v, int offset) const {
    LinkTwists<S> out;
    for (int l = 0; l < kNumLinks; ++l) {
      out.omega[l] = v.omega[kLinkJoint[l] + offset];
      out.v_com[l] = v.v_com[kLinkJoint[l] + offset];
    }
    return out;
  }
  template <class S>
  LinkTwists<S> link_twists(const VecX<S>& q, const VecX<S>& qd) const {
    return twists_of(chain_velocity<S>(pinned_, pose(q), qd), 0);
  }

 private:
  template <class S>
  Vec3<S> com_of(const ChainPose<S>& p) const {
    Vec3<S> s = Vec3<S>::Zero();
    for (std::size_t i = 0; i < pinned_.size(); ++i) s += p.com[i] * S(pinned_[i].mass);
    return s / S(mass_);
  }

  RobotParameters params_;
  double mass_;
  SerialChain pinned_;
  SerialChain floating_;
};

}  // namespace pivot
