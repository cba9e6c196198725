#pragma once
// The outputs of [PA eq. 19] and their Lie derivatives along the stance dynamics M qdd + h = B u:
//   y = [x_s - x_s^d(x_c), y_s - y_s^d(x_c), z_s - z_s^d(x_c), z_c - z_c^d(x_c), q1+q5, q2+q3+q4]
//   y_ddot = L_f^2 y + L_g L_f y u.
// Two forms (docs/controller.md):
// * frozen: the trajectory coefficients k of the plan are held for the tick (what a planner
//   process publishes); y depends on q only;
// * exact: k = k(x_c, y_c, L_x, L_y) is differentiated too, with dL/dt from [PA eq. 2]; the
//   planner's gradient and Hessian come from nested automatic differentiation.
// Both are exact derivatives: J from the chain Jacobians, J-dot qd from the chain's
// velocity-product accelerations (no finite differences).
#include "pivot/controller/gait_planner.hpp"
#include "pivot/model/biped_model.hpp"

namespace pivot {

constexpr int kNumOutputs = 6;
using OutputVector = Eigen::Matrix<double, kNumOutputs, 1>;

struct OutputDynamics {
  OutputVector y = OutputVector::Zero();
  OutputVector y_dot = OutputVector::Zero();
  Eigen::Matrix<double, kNumOutputs, kNumOutputs> LgLf = Eigen::Matrix<double, kNumOutputs, kNumOutputs>::Zero();
  OutputVector Lf2 = OutputVector::Zero();
  Eigen::Matrix<double, kNumOutputs, kNumQ> J = Eigen::Matrix<double, kNumOutputs, kNumQ>::Zero();  // dy/dq
  OutputVector J_dot_qd = OutputVector::Zero();                                                     // y_ddot at qdd = 0
  // Ground reaction on the stance foot, affine in u: f = F_u u + f_0 (stance frame).
  Eigen::Matrix<double, 3, kNumActuated> F_u = Eigen::Matrix<double, 3, kNumActuated>::Zero();
  Eigen::Vector3d f_0 = Eigen::Vector3d::Zero();
  // The moment the ground exerts about the pivot's blocked axis n = x × y_tibia = (0, -sin q1,
  // cos q1), the rotation about the vertical a pin forbids and a real foot holds only by the
  // torsional friction of its patch, affine in u: m_n = Mn_u u + mn_0 [N m]. From the change of
  // the angular momentum about the pivot ([PA eq. 1]): L_dot = tau_gravity + m_n n, with
  // L_dot = A qdd + b (A = dL/dqd from the chain Jacobians, b its velocity-product part).
  Eigen::Matrix<double, 1, kNumActuated> Mn_u = Eigen::Matrix<double, 1, kNumActuated>::Zero();
  double mn_0 = 0;
  // L_dot = L_qdd qdd + L_bias about the pivot (stance frame), and the gravity moment, for checks.
  Eigen::Matrix<double, 3, kNumQ> L_qdd = Eigen::Matrix<double, 3, kNumQ>::Zero();
  Eigen::Vector3d L_bias = Eigen::Vector3d::Zero(), gravity_moment = Eigen::Vector3d::Zero(), blocked_axis = Eigen::Vector3d::UnitZ();
};

OutputDynamics output_dynamics(const BipedModel& model, const GaitPlan& plan, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
OutputDynamics output_dynamics_exact(const BipedModel& model, const GaitParameters& gait, const StepStart& start, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& qd);

// [PA eq. 31]: u = (L_g L_f y)^-1 (-L_f^2 y + mu).
Eigen::Matrix<double, kNumActuated, 1> feedback_linearization(const OutputDynamics& o, const OutputVector& mu);

}  // namespace pivot
