#include "pivot/controller/outputs.hpp"

namespace pivot {

OutputDynamics output_dynamics(const BipedModel& model, const GaitPlan& plan, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd) {
  OutputDynamics o;
  const ChainPose<double> pose = model.pose<double>(q);
  const SerialChain& chain = model.pinned_chain();
  // COM and swing foot: positions, Jacobians, J-dot qd.
  const double m = model.total_mass();
  Eigen::Vector3d rc = Eigen::Vector3d::Zero(), ac = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, kNumQ> Jc = Eigen::Matrix<double, 3, kNumQ>::Zero();
  const ChainBiasAcceleration<double> bias = chain_bias_acceleration<double>(chain, pose, qd);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (chain[i].mass == 0) continue;
    const double w = chain[i].mass / m;
    rc += w * pose.com[i];
    Jc += w * chain_jacobian<double>(chain, pose, i, pose.com[i]).topRows<3>();
    ac += w * bias.point(pose, i, pose.com[i]);
  }
  const std::size_t st = BipedModel::kLinkJoint[kSwingTibia];
  const Eigen::Vector3d rs = chain_point(pose, st, model.swing_foot_local());
  const Eigen::Matrix<double, 3, kNumQ> Js = chain_jacobian<double>(chain, pose, st, rs).topRows<3>();
  const Eigen::Vector3d as = bias.point(pose, st, rs);
  const double xc = rc.x(), xc_dot = Jc.row(0).dot(qd);

  // h_d(x_c): slope s and curvature c along x_c for each desired trajectory.
  const double s_x = plan.xs_d.d1(xc), s_y = plan.ys_d.d1(xc), s_z = plan.zs_d.d1(xc), s_c = plan.zc_d.d1(xc);
  const double c_z = plan.zs_d.d2(xc), c_c = plan.zc_d.d2(xc);
  o.y << rs.x() - plan.xs_d.value(xc), rs.y() - plan.ys_d.value(xc), rs.z() - plan.zs_d.value(xc),
      rc.z() - plan.zc_d.value(xc), q(0) + q(4), q(1) + q(2) + q(3);
  o.J.row(0) = Js.row(0) - s_x * Jc.row(0);
  o.J.row(1) = Js.row(1) - s_y * Jc.row(0);
  o.J.row(2) = Js.row(2) - s_z * Jc.row(0);
  o.J.row(3) = Jc.row(2) - s_c * Jc.row(0);
  o.J.row(4).setZero();
  o.J(4, 0) = o.J(4, 4) = 1;
  o.J.row(5).setZero();
  o.J(5, 1) = o.J(5, 2) = o.J(5, 3) = 1;
  o.y_dot = o.J * qd;
  // y_ddot = J qdd + J-dot qd, where d2/dt2 h_d(x_c) = h_d' x_c_ddot + h_d'' x_c_dot^2.
  o.J_dot_qd << as.x() - s_x * ac.x(), as.y() - s_y * ac.x(), as.z() - s_z * ac.x() - c_z * xc_dot * xc_dot,
      ac.z() - s_c * ac.x() - c_c * xc_dot * xc_dot, 0, 0;
  // Along qdd = M^-1 (B u - h).
  const Eigen::MatrixXd M = chain_mass_matrix<double>(chain, pose);
  const Eigen::VectorXd h =
      chain_inverse_dynamics<double>(chain, pose, qd, Eigen::VectorXd::Zero(kNumQ), model.params().gravity);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
  const Eigen::MatrixXd MinvB = ldlt.solve(Eigen::MatrixXd(BipedModel::actuation()));
  const Eigen::VectorXd Minvh = ldlt.solve(h);
  o.LgLf = o.J * MinvB;
  o.Lf2 = o.J_dot_qd - o.J * Minvh;
  // Newton for the whole robot: f = m (r_c_ddot + g z), r_c_ddot = J_c qdd + J-dot_c qd.
  o.F_u = m * Jc * MinvB;
  o.f_0 = m * (ac - Jc * Minvh + Eigen::Vector3d(0, 0, model.params().gravity));
  return o;
}

Eigen::Matrix<double, kNumActuated, 1> feedback_linearization(const OutputDynamics& o, const OutputVector& mu) {
  return o.LgLf.partialPivLu().solve(mu - o.Lf2);
}

}  // namespace pivot
