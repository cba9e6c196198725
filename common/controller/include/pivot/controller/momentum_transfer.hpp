#pragma once
// Exact transfer of angular momentum and COM at impact (Sec. III-B, [PA eq. 12] [PA eq. 13] [PA eq. 14] [PA eq. 15] [PA eq. 16] [PA eq. 17] [PA eq. 18]), in the old
// stance frame (before relabeling/mirroring to the new one).
#include <Eigen/Dense>

namespace pivot {

struct MomentumTransfer {
  Eigen::Vector3d L_plus;   // about the new pivot, old frame axes [kg m^2/s]
  Eigen::Vector3d rc_plus;  // COM relative to the new pivot [m]
};

// [PA eq. 13] [PA eq. 14]: L+ = L- - r_s- x m v_c-, r_c+ = r_c- - r_s-.
inline MomentumTransfer momentum_transfer(const Eigen::Vector3d& L_minus, const Eigen::Vector3d& rc_minus, const Eigen::Vector3d& vc_minus,
                                          const Eigen::Vector3d& rs_minus, double m) {
  return {L_minus - rs_minus.cross(m * vc_minus), rc_minus - rs_minus};
}

// Planar forms on flat ground (z_s- = 0): [PA eq. 15] [PA eq. 16] sagittal, [PA eq. 17] [PA eq. 18] lateral.
inline double xc_plus(double xc_minus, double xs_minus) { return xc_minus - xs_minus; }   // [PA eq. 15]
inline double Ly_plus(double Ly_minus, double xs_minus, double zc_dot_minus, double m) {  // [PA eq. 16]
  return Ly_minus + m * xs_minus * zc_dot_minus;
}
inline double yc_plus(double yc_minus, double ys_minus) { return yc_minus - ys_minus; }   // [PA eq. 17]
inline double Lx_plus(double Lx_minus, double ys_minus, double zc_dot_minus, double m) {  // [PA eq. 18]
  return Lx_minus - m * ys_minus * zc_dot_minus;
}

}  // namespace pivot
