#pragma once
// Impact map of [PA eq. 4] and the coordinate relabeling at stance switch (Sec. II-C).
// The impact is perfectly inelastic and instantaneous: at the swing foot an impulsive force
// (3 components) and an impulsive moment about the axis that the new stance frame's pivot
// blocks (no yaw) bring the foot to rest; the old stance foot leaves the ground. Solved on the
// 12-DOF floating-base chain: M_e (v+ - v-) = J^T Lambda, J v+ = 0.
#include "pivot/model/body_states.hpp"

namespace pivot {

struct ImpactResult {
  StanceFrame frame;                       // new stance frame (at the old swing foot, other leg)
  Eigen::VectorXd q;                       // q+ in the new frame (relabeled q-)
  Eigen::VectorXd qd;                      // qd+ = Delta(q-) qd- in the new frame
  Eigen::Vector3d impulse;                 // impulsive force on the new stance foot, world [N s]
  Eigen::Vector3d trailing_foot_velocity;  // old stance foot velocity after impact, world
};

// Impact at the swing foot from the pre-impact state (q-, qd-) in `frame`.
ImpactResult impact(const BipedModel& model, const StanceFrame& frame, const Eigen::VectorXd& q_minus, const Eigen::VectorXd& qd_minus);
// Delta(q-) of [PA eq. 4]: qd+ = Delta(q-) qd- (the map is linear in qd-).
Eigen::MatrixXd impact_matrix(const BipedModel& model, const StanceFrame& frame, const Eigen::VectorXd& q_minus);

// Relabeling: the same configuration and motion expressed in the frame at the swing foot.
struct Relabeled {
  StanceFrame frame;
  CanonicalState state;
};
Relabeled relabel(const BipedModel& model, const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

}  // namespace pivot
