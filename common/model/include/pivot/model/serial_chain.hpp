#pragma once
// A serial chain of single-axis joints with rigid links, and the recursive Newton-Euler
// algorithm on it, templated on the scalar type (double or Eigen::AutoDiffScalar).
//
// Link i is the rigid body that follows joint i. Its frame is
//   T_i = T_{i-1} * Trans(offset_i) * Joint_i(q_i),
// where offset_i is given in frame i-1 and the joint rotates about (or slides along) a unit axis
// of its own frame. The base frame T_0 is the world (the stance pivot for the biped).
#include <vector>

#include "pivot/model/types.hpp"

namespace pivot {

enum class JointAxis { X, Y, Z };
enum class JointKind { Revolute, Prismatic };

struct ChainJoint {
  JointKind kind = JointKind::Revolute;
  JointAxis axis = JointAxis::X;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();   // joint origin in the parent link frame
  double mass = 0;                                    // link after the joint (0: massless frame)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // link COM in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, link frame
};

using SerialChain = std::vector<ChainJoint>;

// World-frame pose of every link of a chain at configuration q.
template <class S>
struct ChainPose {
  std::vector<Mat3<S>> R;       // link orientation
  std::vector<Vec3<S>> origin;  // joint origin (world)
  std::vector<Vec3<S>> axis;    // joint axis (world)
  std::vector<Vec3<S>> com;     // link COM (world)
};

namespace detail {
inline Eigen::Vector3d unit(JointAxis a) {
  return a == JointAxis::X ? Eigen::Vector3d::UnitX() : a == JointAxis::Y ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
}
template <class S>
Mat3<S> joint_rotation(JointAxis a, const S& q) {
  return a == JointAxis::X ? rot_x(q) : a == JointAxis::Y ? rot_y(q) : rot_z(q);
}
}  // namespace detail

template <class S>
ChainPose<S> chain_pose(const SerialChain& chain, const VecX<S>& q) {
  const std::size_t n = chain.size();
  ChainPose<S> p;
  p.R.resize(n);
  p.origin.resize(n);
  p.axis.resize(n);
  p.com.resize(n);
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> o = Vec3<S>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const ChainJoint& j = chain[i];
    o = o + R * j.offset.cast<S>();
    const Vec3<S> a_local = detail::unit(j.axis).cast<S>();
    p.axis[i] = R * a_local;
    if (j.kind == JointKind::Revolute) {
      R = R * detail::joint_rotation<S>(j.axis, q(i));
    } else {
      o = o + p.axis[i] * q(i);
    }
    p.R[i] = R;
    p.origin[i] = o;
    p.com[i] = o + R * j.com.cast<S>();
  }
  return p;
}

// World point rigidly attached to link `link` at `local` (link frame).
template <class S>
Vec3<S> chain_point(const ChainPose<S>& p, std::size_t link, const Eigen::Vector3d& local) {
  return p.origin[link] + p.R[link] * local.cast<S>();
}

// Geometric Jacobian (rows 0-2 linear velocity of a world point on `link`, rows 3-5 angular
// velocity of `link`) with respect to the chain's joint rates.
template <class S>
Eigen::Matrix<S, 6, Eigen::Dynamic> chain_jacobian(const SerialChain& chain, const ChainPose<S>& p, std::size_t link,
                                                   const Vec3<S>& point) {
  Eigen::Matrix<S, 6, Eigen::Dynamic> J(6, chain.size());
  J.setZero();
  for (std::size_t j = 0; j <= link; ++j) {
    if (chain[j].kind == JointKind::Revolute) {
      J.template block<3, 1>(0, j) = p.axis[j].cross(point - p.origin[j]);
      J.template block<3, 1>(3, j) = p.axis[j];
    } else {
      J.template block<3, 1>(0, j) = p.axis[j];
    }
  }
  return J;
}

// Link velocities (world): angular velocity and COM velocity of every link.
template <class S>
struct ChainVelocity {
  std::vector<Vec3<S>> omega;
  std::vector<Vec3<S>> v_com;
};

template <class S>
ChainVelocity<S> chain_velocity(const SerialChain& chain, const ChainPose<S>& p, const VecX<S>& qd) {
  const std::size_t n = chain.size();
  ChainVelocity<S> v;
  v.omega.resize(n);
  v.v_com.resize(n);
  Vec3<S> w = Vec3<S>::Zero();
  Vec3<S> vo = Vec3<S>::Zero();  // velocity of the current joint origin
  Vec3<S> prev_o = Vec3<S>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    vo = vo + w.cross(p.origin[i] - prev_o);  // origin i rides on link i-1
    if (chain[i].kind == JointKind::Revolute)
      w = w + p.axis[i] * qd(i);
    else
      vo = vo + p.axis[i] * qd(i);
    prev_o = p.origin[i];
    v.omega[i] = w;
    v.v_com[i] = vo + w.cross(p.com[i] - p.origin[i]);
  }
  return v;
}

// Velocity-product ("J-dot qd") accelerations: with qdd = 0 and no gravity, the angular
// acceleration of every link and the linear acceleration of every joint origin.
template <class S>
struct ChainBiasAcceleration {
  std::vector<Vec3<S>> omega, alpha, a_origin;
  // Acceleration of a point rigidly attached to `link`.
  Vec3<S> point(const ChainPose<S>& p, std::size_t link, const Vec3<S>& world_point) const {
    const Vec3<S> r = world_point - p.origin[link];
    return a_origin[link] + alpha[link].cross(r) + omega[link].cross(omega[link].cross(r));
  }
};

template <class S>
ChainBiasAcceleration<S> chain_bias_acceleration(const SerialChain& chain, const ChainPose<S>& p, const VecX<S>& qd) {
  const std::size_t n = chain.size();
  ChainBiasAcceleration<S> b;
  b.omega.resize(n);
  b.alpha.resize(n);
  b.a_origin.resize(n);
  Vec3<S> w = Vec3<S>::Zero(), dw = Vec3<S>::Zero(), ao = Vec3<S>::Zero(), prev_o = Vec3<S>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3<S> d = p.origin[i] - prev_o;
    ao = ao + dw.cross(d) + w.cross(w.cross(d));
    const Vec3<S>& z = p.axis[i];
    if (chain[i].kind == JointKind::Revolute) {
      dw = dw + w.cross(z * qd(i));
      w = w + z * qd(i);
    } else {
      ao = ao + S(2) * w.cross(z * qd(i));
    }
    prev_o = p.origin[i];
    b.omega[i] = w;
    b.alpha[i] = dw;
    b.a_origin[i] = ao;
  }
  return b;
}

// Recursive Newton-Euler: generalized forces tau = M(q) qdd + C(q,qd) qd + G(q), and the force
// the base exerts on link 0 (world frame, at the base origin) in base_force if given.
// gravity is the magnitude of g along -z (0 turns gravity off).
template <class S>
VecX<S> chain_inverse_dynamics(const SerialChain& chain, const ChainPose<S>& p, const VecX<S>& qd, const VecX<S>& qdd, const S& gravity,
                               Vec3<S>* base_force = nullptr) {
  const std::size_t n = chain.size();
  std::vector<Vec3<S>> w(n), dw(n), a_com(n);
  Vec3<S> wi = Vec3<S>::Zero(), dwi = Vec3<S>::Zero();
  Vec3<S> ao(S(0), S(0), gravity);  // base acceleration +g z models gravity
  Vec3<S> prev_o = Vec3<S>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3<S> d = p.origin[i] - prev_o;
    ao = ao + dwi.cross(d) + wi.cross(wi.cross(d));
    const Vec3<S>& z = p.axis[i];
    if (chain[i].kind == JointKind::Revolute) {
      dwi = dwi + z * qdd(i) + wi.cross(z * qd(i));
      wi = wi + z * qd(i);
    } else {
      ao = ao + z * qdd(i) + S(2) * wi.cross(z * qd(i));
    }
    prev_o = p.origin[i];
    w[i] = wi;
    dw[i] = dwi;
    const Vec3<S> c = p.com[i] - p.origin[i];
    a_com[i] = ao + dwi.cross(c) + wi.cross(wi.cross(c));
  }
  VecX<S> tau(n);
  Vec3<S> f = Vec3<S>::Zero(), nm = Vec3<S>::Zero();  // force/moment from link i+1 on link i
  for (std::size_t k = n; k-- > 0;) {
    const ChainJoint& j = chain[k];
    const Vec3<S> c = p.com[k] - p.origin[k];
    const S m = S(j.mass);
    const Mat3<S> Iw = p.R[k] * j.inertia.cast<S>() * p.R[k].transpose();
    const Vec3<S> f_link = a_com[k] * m;
    const Vec3<S> n_link = Iw * dw[k] + w[k].cross(Iw * w[k]) + c.cross(f_link);
    Vec3<S> next_arm = Vec3<S>::Zero();
    if (k + 1 < n) next_arm = p.origin[k + 1] - p.origin[k];
    const Vec3<S> f_new = f_link + f;
    const Vec3<S> n_new = n_link + nm + next_arm.cross(f);
    f = f_new;
    nm = n_new;
    tau(k) = j.kind == JointKind::Revolute ? p.axis[k].dot(nm) : p.axis[k].dot(f);
  }
  if (base_force) *base_force = f;
  return tau;
}

// Joint-space mass matrix by columns of the RNEA (zero velocity, no gravity).
template <class S>
MatX<S> chain_mass_matrix(const SerialChain& chain, const ChainPose<S>& p) {
  const Eigen::Index n = static_cast<Eigen::Index>(chain.size());
  MatX<S> M(n, n);
  const VecX<S> zero = VecX<S>::Zero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    VecX<S> e = VecX<S>::Zero(n);
    e(j) = S(1);
    M.col(j) = chain_inverse_dynamics<S>(chain, p, zero, e, S(0));
  }
  return S(0.5) * (M + M.transpose());
}

}  // namespace pivot
