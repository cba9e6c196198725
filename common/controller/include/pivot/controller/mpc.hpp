#pragma once
// Model Predictive Control of Sec. IV-E, [PA eq. 32] [PA eq. 33]: after feedback linearization [PA eq. 31] the
// outputs are decoupled double integrators eta_i = (y_i, y_i_dot),
//   eta_{k+1} = F eta_k + G mu_k,  F = [1 dT; 0 1],  G = [0; dT]                       [PA eq. 32]
// and the QP
//   min sum_{k=1..N} eta_k' P_eps eta_k + sum_{k=0..N-1} mu_k' R mu_k                  [PA eq. 33]
//   s.t. |A_0 mu_k + b_0| <= u_max  (torques, A_0 = LgLf^-1, b_0 = -LgLf^-1 Lf2)
//        y_dot_zc(N) = z_c_dot target of [PA eq. 23], softened by a heavily weighted slack,
// extended (like the torque bounds, with the current state's matrices at every k) by the
// contact conditions of the point foot: the ground reaction f = F_mu mu + f_0 must push
// (f_z >= fz_min) and stay inside the friction pyramid |f_x|, |f_y| <= friction/sqrt(2) f_z.
// P_eps = I_eps P I_eps with P the CARE solution of the double integrator (Q = I, R = 1) and
// I_eps = diag(eps, 1): position errors weighted by eps relative to velocities.
// The cost separates per output and only the inequalities couple them: when none is active
// the optimum is the per-output closed-form (KKT) solution. Otherwise, by default (and in
// deploy/config: `bounds: first_step`) the inequalities hold at k = 0 only and the reduced
// 6-variable QP is solved by Hildreth's method; with bounds_all_steps (the paper) Ipopt solves
// the coupled QP over the whole horizon, warm-started from the closed form.
#include <chrono>
#include <map>
#include <memory>

#include <Eigen/Dense>

namespace pivot {

struct MpcConfig {
  double dt = 0.02;           // Delta T of [PA eq. 32] [s]
  double epsilon = 100;       // I_eps = diag(eps, 1)
  double r = 0.001;           // R = r I
  int max_horizon = 40;       // cap on N = ceil(T / dT)
  double slack_weight = 1e8;  // weight of the softened equality [PA eq. 23]
  int ipopt_max_iter = 50;
  double bound_tolerance = 1e-6;  // |u| may exceed u_max by this before Ipopt is called [N m]
  // Where the inequalities apply: at every k with A_0, b_0 (the paper; coupled QP by Ipopt), or
  // at k = 0 only, where the QP reduces exactly to 6 variables (one per output, the others
  // eliminated) solved by Hildreth's dual coordinate ascent in microseconds.
  bool bounds_all_steps = false;  // as deploy/config/controller.yaml (`bounds: first_step`)
  int dual_max_iterations = 2000;
  void validate() const;
};

enum class MpcStatus { ClosedForm, IpoptOptimal, IpoptAcceptable, Fallback, FirstStepQp };
const char* mpc_status_name(MpcStatus s);

struct MpcProblem {
  Eigen::Matrix<double, 6, 1> y = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> y_dot = Eigen::Matrix<double, 6, 1>::Zero();
  int horizon = 1;             // N
  double last_step = 0;        // length of the last interval (<= dT; 0: dT), so the
                               // horizon ends exactly at the predicted impact T
  int equality_output = 3;     // the z_c output carries [PA eq. 23]; -1: none
  double equality_target = 0;  // y_dot of that output at k = N
  Eigen::Matrix<double, 6, 6> A0 = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix<double, 6, 1> b0 = Eigen::Matrix<double, 6, 1>::Zero();
  double u_max = 250;
  // Ground reaction at the pivot as an affine function of mu (stance frame); off if !contact.
  bool contact = false;
  Eigen::Matrix<double, 3, 6> F_mu = Eigen::Matrix<double, 3, 6>::Zero();
  Eigen::Vector3d f_0 = Eigen::Vector3d::Zero();
  double fz_min = 0;      // [N]
  double friction = 0.6;  // cone used by the QP (inner pyramid)
  // Moment of the ground about the pin's blocked (near-vertical) axis, affine in mu, and the
  // torsional friction it must stay within: |m_n| <= torsional f_z [m]; 0: no such rows.
  Eigen::Matrix<double, 1, 6> M_mu = Eigen::Matrix<double, 1, 6>::Zero();
  double m_0 = 0;
  double torsional = 0;
  // All inequalities as G mu_k <= h (torque bounds first: rows 0-11).
  void inequalities(Eigen::MatrixXd& G, Eigen::VectorXd& h) const;
};

struct MpcSolution {
  MpcStatus status = MpcStatus::ClosedForm;
  Eigen::MatrixXd mu;  // 6 x N: mu_k in column k
  Eigen::Matrix<double, 6, 1> mu0 = Eigen::Matrix<double, 6, 1>::Zero();
  int horizon = 0;
  int iterations = 0;
  double solve_time_us = 0;
  double slack = 0;            // y_dot_zc(N) - target
  unsigned active_bounds = 0;  // bit i: joint i at its bound at k = 0
  double cost = 0;
  double max_abs_torque = 0;                         // max_k |A0 mu_k + b0|
  double max_violation = 0;                          // max_k max(G mu_k - h) (<= 0 when feasible)
  Eigen::Vector3d force0 = Eigen::Vector3d::Zero();  // predicted ground reaction at k = 0
  bool yaw_limit_dropped = false;                    // the torsional rows made the QP infeasible and were left out
};

class MpcSolver {
 public:
  explicit MpcSolver(const MpcConfig& config);
  ~MpcSolver();
  MpcSolution solve(const MpcProblem& problem);
  const MpcConfig& config() const { return config_; }
  // The terminal/stage weight P_eps (2 x 2).
  const Eigen::Matrix2d& P_eps() const { return P_eps_; }
  // Closed form only; if it violates an inequality, *needs_ipopt is set and the first input is
  // the closed form's with its torques clipped (the asynchronous real-time path).
  MpcSolution solve_closed_form(const MpcProblem& problem, bool* needs_ipopt);
  // Solve the literal dense problem with Ipopt even when no bound is active (benchmarks).
  MpcSolution solve_with_ipopt(const MpcProblem& problem);
  // The first-step problem (inequalities at k = 0 only) solved by Ipopt: the reference the
  // Hildreth solution of solve() is tested against.
  MpcSolution solve_first_step_with_ipopt(const MpcProblem& problem);

  struct Condensed;  // per-horizon condensed matrices (cached)

 private:
  const Condensed& condensed(int N, double last_step);
  MpcSolution closed_form(const MpcProblem& p, const Condensed& c) const;
  MpcSolution ipopt(const MpcProblem& p, const Condensed& c, const MpcSolution& start, int constrained_steps);
  MpcSolution first_step_qp(const MpcProblem& p, const Condensed& c, const MpcSolution& unconstrained) const;

  MpcConfig config_;
  Eigen::Matrix2d P_eps_;
  std::map<int, std::unique_ptr<Condensed>> cache_;  // full-length horizons by N
  std::unique_ptr<Condensed> scratch_;               // the current shortened horizon
  Eigen::MatrixXd last_mu_;
};

}  // namespace pivot
