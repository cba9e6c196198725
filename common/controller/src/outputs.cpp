#include "pivot/controller/outputs.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <array>

namespace pivot {

namespace {

// Desired values of outputs 1-4 as functions of p = (x_c, y_c, l_x, l_y): gradient and Hessian.
struct DesiredDerivatives {
  Eigen::Vector4d H = Eigen::Vector4d::Zero();
  Eigen::Matrix4d grad = Eigen::Matrix4d::Zero();  // row i: dH_i/dp
  std::array<Eigen::Matrix4d, 4> hess{};           // d2H_i/dp2
};

// Frozen coefficients: H_i depends on p only through the phase variable x_c.
DesiredDerivatives frozen_desired(const GaitPlan& plan, double xc) {
  DesiredDerivatives d;
  const std::array<PhaseValue<double>, 4> h = desired_outputs(plan, xc);
  for (auto& m : d.hess) m.setZero();
  for (int i = 0; i < 4; ++i) {
    d.H(i) = h[i].v;
    d.grad(i, 0) = h[i].d1;
    d.hess[i](0, 0) = h[i].d2;
  }
  return d;
}

// Exact: the planner's coefficients follow p, differentiated twice by nested AutoDiff.
DesiredDerivatives exact_desired(const GaitParameters& gait, double g, const StepStart& start, const Eigen::Vector4d& p) {
  using AD1 = Eigen::AutoDiffScalar<Eigen::Vector4d>;
  using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD1, 4, 1>>;
  AD2 x[4];
  for (int i = 0; i < 4; ++i) {
    x[i].value() = AD1(p(i), 4, i);
    x[i].derivatives() = Eigen::Matrix<AD1, 4, 1>::Unit(4, i);
    for (int j = 0; j < 4; ++j) x[i].derivatives()(j).derivatives() = Eigen::Vector4d::Zero();
  }
  PlannerStateT<AD2> s;
  s.xc = x[0];
  s.yc = x[1];
  s.lx = x[2];
  s.ly = x[3];
  const GaitPlanT<AD2> plan = plan_step<AD2>(gait, g, start, s);
  const std::array<PhaseValue<AD2>, 4> h = desired_outputs<AD2>(plan, x[0]);
  const AD2 H[4] = {h[0].v, h[1].v, h[2].v, h[3].v};
  DesiredDerivatives d;
  for (int i = 0; i < 4; ++i) {
    d.H(i) = H[i].value().value();
    d.grad.row(i) = H[i].value().derivatives().transpose();
    for (int j = 0; j < 4; ++j) d.hess[i].row(j) = H[i].derivatives()(j).derivatives().transpose();
  }
  return d;
}

struct Kinematics {
  Eigen::Vector3d rc, ac, rs, as;  // COM and swing foot, their J-dot qd
  Eigen::Matrix<double, 3, kNumQ> Jc, Js;
  Eigen::Matrix<double, 3, kNumQ> LA;  // L_dot = LA qdd + Lb about the pivot
  Eigen::Vector3d Lb;
  Eigen::MatrixXd MinvB;
  Eigen::VectorXd Minvh;
  double m = 0;
};

Kinematics kinematics(const BipedModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Kinematics k;
  const ChainPose<double> pose = model.pose<double>(q);
  const SerialChain& chain = model.pinned_chain();
  k.m = model.total_mass();
  k.rc.setZero();
  k.ac.setZero();
  k.Jc.setZero();
  k.LA.setZero();
  k.Lb.setZero();
  const ChainBiasAcceleration<double> bias = chain_bias_acceleration<double>(chain, pose, qd);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (chain[i].mass == 0) continue;
    const double w = chain[i].mass / k.m;
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J = chain_jacobian<double>(chain, pose, i, pose.com[i]);
    const Eigen::Vector3d a = bias.point(pose, i, pose.com[i]);
    k.rc += w * pose.com[i];
    k.Jc += w * J.topRows<3>();
    k.ac += w * a;
    // L about the pivot = sum m r x v + I w; its rate (the pivot fixed): sum m r x a + I w_dot + w x I w.
    const Eigen::Matrix3d Iw = pose.R[i] * chain[i].inertia * pose.R[i].transpose();
    Eigen::Matrix3d rx;
    rx << 0, -pose.com[i].z(), pose.com[i].y(), pose.com[i].z(), 0, -pose.com[i].x(), -pose.com[i].y(), pose.com[i].x(), 0;
    const Eigen::Vector3d& om = bias.omega[i];
    k.LA += chain[i].mass * rx * J.topRows<3>() + Iw * J.bottomRows<3>();
    k.Lb += chain[i].mass * pose.com[i].cross(a) + Iw * bias.alpha[i] + om.cross(Iw * om);
  }
  const std::size_t st = BipedModel::kLinkJoint[kSwingTibia];
  k.rs = chain_point(pose, st, model.swing_foot_local());
  k.Js = chain_jacobian<double>(chain, pose, st, k.rs).topRows<3>();
  k.as = bias.point(pose, st, k.rs);
  const Eigen::MatrixXd M = chain_mass_matrix<double>(chain, pose);
  const Eigen::VectorXd h = chain_inverse_dynamics<double>(chain, pose, qd, Eigen::VectorXd::Zero(kNumQ), model.params().gravity);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
  k.MinvB = ldlt.solve(Eigen::MatrixXd(BipedModel::actuation()));
  k.Minvh = ldlt.solve(h);
  return k;
}

// y = h(q) - H(p(q, qd)) with p = (x_c, y_c, l_x, l_y), dp/dt = (x_c_dot, y_c_dot, -g y_c, g x_c)
// ([PA eq. 2]), d2p/dt2 = (x_c_ddot, y_c_ddot, -g y_c_dot, g x_c_dot).
OutputDynamics assemble(const BipedModel& model, const Kinematics& k, const DesiredDerivatives& d, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd) {
  OutputDynamics o;
  const double g = model.params().gravity;
  const Eigen::Vector3d vc = k.Jc * qd;
  const Eigen::Vector4d pd(vc.x(), vc.y(), -g * k.rc.y(), g * k.rc.x());
  // d2p/dt2 = A_p qdd + b_p.
  Eigen::Matrix<double, 4, kNumQ> Ap = Eigen::Matrix<double, 4, kNumQ>::Zero();
  Ap.row(0) = k.Jc.row(0);
  Ap.row(1) = k.Jc.row(1);
  const Eigen::Vector4d bp(k.ac.x(), k.ac.y(), -g * vc.y(), g * vc.x());
  const Eigen::Vector3d h_pos(k.rs.x(), k.rs.y(), k.rs.z());
  for (int i = 0; i < 4; ++i) {
    const Eigen::Matrix<double, 1, kNumQ> Jh =
        i < 3 ? Eigen::Matrix<double, 1, kNumQ>(k.Js.row(i)) : Eigen::Matrix<double, 1, kNumQ>(k.Jc.row(2));
    const double hq = i < 3 ? h_pos(i) : k.rc.z();
    const double hb = i < 3 ? k.as(i) : k.ac.z();
    o.y(i) = hq - d.H(i);
    o.y_dot(i) = Jh.dot(qd) - d.grad.row(i).dot(pd);
    o.J.row(i) = Jh - d.grad.row(i) * Ap;
    o.J_dot_qd(i) = hb - d.grad.row(i).dot(bp) - pd.dot(d.hess[i] * pd);
  }
  o.y(4) = q(0) + q(4);
  o.y(5) = q(1) + q(2) + q(3);
  o.J.row(4).setZero();
  o.J(4, 0) = o.J(4, 4) = 1;
  o.J.row(5).setZero();
  o.J(5, 1) = o.J(5, 2) = o.J(5, 3) = 1;
  o.y_dot(4) = o.J.row(4).dot(qd);
  o.y_dot(5) = o.J.row(5).dot(qd);
  o.J_dot_qd(4) = o.J_dot_qd(5) = 0;
  // Along qdd = M^-1 (B u - h).
  o.LgLf = o.J * k.MinvB;
  o.Lf2 = o.J_dot_qd - o.J * k.Minvh;
  // Newton for the whole robot: f = m (r_c_ddot + g z), r_c_ddot = J_c qdd + J-dot_c qd.
  o.F_u = k.m * k.Jc * k.MinvB;
  o.f_0 = k.m * (k.ac - k.Jc * k.Minvh + Eigen::Vector3d(0, 0, g));
  // The ground's moment about the blocked axis: m_n = n . (L_dot - r_c x (-m g z)).
  o.L_qdd = k.LA;
  o.L_bias = k.Lb;
  o.gravity_moment = k.rc.cross(Eigen::Vector3d(0, 0, -k.m * g));
  o.blocked_axis = Eigen::Vector3d(0, -std::sin(q(0)), std::cos(q(0)));
  o.Mn_u = o.blocked_axis.transpose() * k.LA * k.MinvB;
  o.mn_0 = o.blocked_axis.dot(-k.LA * k.Minvh + k.Lb - o.gravity_moment);
  return o;
}

}  // namespace

OutputDynamics output_dynamics(const BipedModel& model, const GaitPlan& plan, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const Kinematics k = kinematics(model, q, qd);
  return assemble(model, k, frozen_desired(plan, k.rc.x()), q, qd);
}

OutputDynamics output_dynamics_exact(const BipedModel& model, const GaitParameters& gait, const StepStart& start, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& qd) {
  const Kinematics k = kinematics(model, q, qd);
  const Eigen::Vector3d L = model.angular_momentum<double>(q, qd) / k.m;
  const Eigen::Vector4d p(k.rc.x(), k.rc.y(), L.x(), L.y());
  return assemble(model, k, exact_desired(gait, model.params().gravity, start, p), q, qd);
}

Eigen::Matrix<double, kNumActuated, 1> feedback_linearization(const OutputDynamics& o, const OutputVector& mu) {
  return o.LgLf.partialPivLu().solve(mu - o.Lf2);
}

}  // namespace pivot
