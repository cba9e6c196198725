#include "pivot/controller/mpc.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pivot {

constexpr int kOut = 6;

void MpcConfig::validate() const {
  auto check = [](bool ok, const char* name, double v) {
    if (!ok || !std::isfinite(v))
      throw std::invalid_argument(std::string("mpc parameter '") + name + "' out of range: " + std::to_string(v));
  };
  check(dt > 0 && dt < 0.2, "dt", dt);
  check(epsilon > 0, "epsilon", epsilon);
  check(r > 0, "r", r);
  check(max_horizon >= 1 && max_horizon <= 200, "max_horizon", max_horizon);
  check(slack_weight > 0, "slack_weight", slack_weight);
  check(ipopt_max_iter >= 1, "ipopt_max_iter", ipopt_max_iter);
  check(bound_tolerance >= 0, "bound_tolerance", bound_tolerance);
}

const char* mpc_status_name(MpcStatus s) {
  switch (s) {
    case MpcStatus::ClosedForm: return "closed_form";
    case MpcStatus::IpoptOptimal: return "ipopt_optimal";
    case MpcStatus::IpoptAcceptable: return "ipopt_acceptable";
    case MpcStatus::FirstStepQp: return "first_step_qp";
    default: return "fallback";
  }
}

void MpcProblem::inequalities(Eigen::MatrixXd& G, Eigen::VectorXd& h) const {
  const int rows = 12 + (contact ? 5 : 0) + (contact && torsional > 0 ? 2 : 0);
  G.resize(rows, 6);
  h.resize(rows);
  G.topRows(6) = A0;
  h.head(6) = Eigen::VectorXd::Constant(6, u_max) - b0;
  G.middleRows(6, 6) = -A0;
  h.segment(6, 6) = Eigen::VectorXd::Constant(6, u_max) + b0;
  if (contact) {
    const double c = friction / std::sqrt(2.0);
    // -f_z <= -fz_min
    G.row(12) = -F_mu.row(2);
    h(12) = f_0.z() - fz_min;
    // +-f_x - c f_z <= 0, +-f_y - c f_z <= 0
    for (int a = 0; a < 2; ++a)
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        const int r = 13 + 2 * a + (sgn > 0);
        G.row(r) = sgn * F_mu.row(a) - c * F_mu.row(2);
        h(r) = -(sgn * f_0(a) - c * f_0.z());
      }
    // +-m_n - torsional f_z <= 0: the yaw moment the foot's patch can hold.
    if (torsional > 0)
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        const int r = 17 + (sgn > 0);
        G.row(r) = sgn * M_mu - torsional * F_mu.row(2);
        h(r) = -(sgn * m_0 - torsional * f_0.z());
      }
  }
}

// Condensed form of one output over N steps: eta_k = E_k eta0 + B_k mu (mu = mu_0..mu_{N-1}),
// so that its part of the cost [PA eq. 33] is 1/2 mu' H mu + f' mu + eta0' C eta0 with f = 2 W eta0
// (H_eq and the term of linear_term() add the softened equality [PA eq. 23] for the z_c output).
struct MpcSolver::Condensed {
  int N = 0;
  Eigen::MatrixXd H, H_eq;  // Hessians without / with the softened equality
  Eigen::MatrixXd W;        // f = 2 W eta0 (N x 2)
  Eigen::Matrix2d C;        // constant part: eta0' C eta0
  Eigen::LLT<Eigen::MatrixXd> llt, llt_eq;
  Eigen::VectorXd e;  // y_dot_N = y_dot_0 + e' mu
};

MpcSolver::MpcSolver(const MpcConfig& config) : config_(config) {
  config_.validate();
  // CARE of the double integrator with Q = I, R = 1: P = [sqrt(3) 1; 1 sqrt(3)].
  Eigen::Matrix2d P;
  P << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  const Eigen::Matrix2d Ie = Eigen::Vector2d(config_.epsilon, 1).asDiagonal();
  P_eps_ = Ie * P * Ie;
}

MpcSolver::~MpcSolver() = default;

const MpcSolver::Condensed& MpcSolver::condensed(int N, double last_step) {
  // Intervals d_0..d_{N-1}: dT each, the last one last_step. Full-length horizons are cached;
  // a shortened last interval is built exactly (no rounding: the map must stay smooth in T).
  const double d = config_.dt;
  const double last = (last_step > 0 && last_step < d) ? std::max(last_step, 1e-4) : d;
  const bool full = last == d;
  if (full) {
    auto it = cache_.find(N);
    if (it != cache_.end()) return *it->second;
  }
  auto c = std::make_unique<Condensed>();
  c->N = N;
  Eigen::VectorXd dt = Eigen::VectorXd::Constant(N, d);
  dt(N - 1) = last;
  c->H = Eigen::MatrixXd::Identity(N, N) * 2 * config_.r;
  c->W = Eigen::MatrixXd::Zero(N, 2);
  c->C.setZero();
  // eta_{k+1} = [1 d_k; 0 1] eta_k + [0; d_k] mu_k ([PA eq. 32] with interval d_k).
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2, N);
  Eigen::Matrix2d E = Eigen::Matrix2d::Identity();
  for (int k = 1; k <= N; ++k) {
    const double dk = dt(k - 1);
    B.row(0) += dk * B.row(1);  // position integrates the previous velocity
    B(1, k - 1) = dk;
    E(0, 1) += dk;
    c->H += 2 * B.transpose() * P_eps_ * B;
    c->W += B.transpose() * P_eps_ * E;
    c->C += E.transpose() * P_eps_ * E;
  }
  c->e = dt;
  c->H_eq = c->H + 2 * config_.slack_weight * c->e * c->e.transpose();
  c->llt.compute(c->H);
  c->llt_eq.compute(c->H_eq);
  if (full) return *(cache_[N] = std::move(c));
  scratch_ = std::move(c);
  return *scratch_;
}

namespace {

// Linear term of output i: f = 2 W eta0 (+ 2 w e (y_dot0 - target) with the equality).
Eigen::VectorXd linear_term(const MpcSolver::Condensed& c, const MpcProblem& p, int i, double w) {
  Eigen::VectorXd f = 2 * c.W * Eigen::Vector2d(p.y(i), p.y_dot(i));
  if (i == p.equality_output) f += 2 * w * c.e * (p.y_dot(i) - p.equality_target);
  return f;
}

void finish(MpcSolution& s, const MpcProblem& p, const MpcSolver::Condensed& c, double w, const Eigen::Matrix2d&) {
  s.horizon = c.N;
  s.mu0 = s.mu.col(0);
  s.cost = 0;
  for (int i = 0; i < kOut; ++i) {
    const Eigen::VectorXd mi = s.mu.row(i).transpose();
    const Eigen::Vector2d eta0(p.y(i), p.y_dot(i));
    const Eigen::MatrixXd& H = i == p.equality_output ? c.H_eq : c.H;
    s.cost += 0.5 * mi.dot(H * mi) + linear_term(c, p, i, w).dot(mi) + eta0.dot(c.C * eta0);
    if (i == p.equality_output) {
      s.cost += w * std::pow(p.y_dot(i) - p.equality_target, 2);
      s.slack = p.y_dot(i) + c.e.dot(mi) - p.equality_target;
    }
  }
  s.max_abs_torque = 0;
  s.active_bounds = 0;
  Eigen::MatrixXd G;
  Eigen::VectorXd h;
  p.inequalities(G, h);
  s.max_violation = -1e300;
  for (int k = 0; k < c.N; ++k) {
    const Eigen::Matrix<double, 6, 1> u = p.A0 * s.mu.col(k) + p.b0;
    s.max_abs_torque = std::max(s.max_abs_torque, u.cwiseAbs().maxCoeff());
    s.max_violation = std::max(s.max_violation, (G * s.mu.col(k) - h).maxCoeff());
    if (k == 0)
      for (int j = 0; j < 6; ++j)
        if (std::abs(u(j)) >= p.u_max - 1e-3) s.active_bounds |= 1u << j;
  }
  s.force0 = p.F_mu * s.mu.col(0) + p.f_0;
}

class CoupledQp : public Ipopt::TNLP {
 public:
  // The inequalities hold at k = 0..constrained_steps-1 (N: the paper's problem; 1: the
  // first-step problem, as a reference for Hildreth's solution).
  CoupledQp(const MpcProblem& p, const MpcSolver::Condensed& c, double w, const Eigen::MatrixXd& start, int constrained_steps)
      : result(start), p_(p), c_(c), N_(c.N), K_(std::clamp(constrained_steps, 1, c.N)), start_(start) {
    for (int i = 0; i < kOut; ++i) f_[i] = linear_term(c, p, i, w);
    p.inequalities(G_, h_);
    R_ = static_cast<int>(G_.rows());
  }
  Eigen::MatrixXd result;  // 6 x N
  bool ok = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = kOut * N_;
    m = R_ * K_;
    nnz_jac = R_ * kOut * K_;
    nnz_h = kOut * N_ * (N_ + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index, Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (int i = 0; i < n; ++i) {
      xl[i] = -2e19;
      xu[i] = 2e19;
    }
    for (int k = 0; k < K_; ++k)
      for (int j = 0; j < R_; ++j) {
        gl[R_ * k + j] = -2e19;
        gu[R_ * k + j] = h_(j);
      }
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool,
                          Ipopt::Number*) override {
    for (int k = 0; k < N_; ++k)
      for (int i = 0; i < kOut; ++i) x[kOut * k + i] = start_(i, k);
    return true;
  }
  const Eigen::MatrixXd& H(int i) const { return i == p_.equality_output ? c_.H_eq : c_.H; }
  Eigen::VectorXd mu_of(const Ipopt::Number* x, int i) const {
    Eigen::VectorXd v(N_);
    for (int k = 0; k < N_; ++k) v(k) = x[kOut * k + i];
    return v;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = 0;
    for (int i = 0; i < kOut; ++i) {
      const Eigen::VectorXd m = mu_of(x, i);
      f += 0.5 * m.dot(H(i) * m) + f_[i].dot(m);
    }
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    for (int i = 0; i < kOut; ++i) {
      const Eigen::VectorXd gi = H(i) * mu_of(x, i) + f_[i];
      for (int k = 0; k < N_; ++k) g[kOut * k + i] = gi(k);
    }
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    for (int k = 0; k < K_; ++k) {
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> mk(x + kOut * k);
      const Eigen::VectorXd a = G_ * mk;
      for (int j = 0; j < R_; ++j) g[R_ * k + j] = a(j);
    }
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
                  Ipopt::Number* values) override {
    int n = 0;
    for (int k = 0; k < K_; ++k)
      for (int j = 0; j < R_; ++j)
        for (int i = 0; i < kOut; ++i, ++n) {
          if (values)
            values[n] = G_(j, i);
          else {
            rows[n] = R_ * k + j;
            cols[n] = kOut * k + i;
          }
        }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index,
              Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    int n = 0;
    for (int i = 0; i < kOut; ++i)
      for (int k = 0; k < N_; ++k)
        for (int l = 0; l <= k; ++l, ++n) {
          if (values)
            values[n] = obj_factor * H(i)(k, l);
          else {
            rows[n] = kOut * k + i;
            cols[n] = kOut * l + i;
          }
        }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index, const Ipopt::Number* x, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    ok = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    for (int k = 0; k < N_; ++k)
      for (int i = 0; i < kOut; ++i) result(i, k) = x[kOut * k + i];
  }

 private:
  const MpcProblem& p_;
  const MpcSolver::Condensed& c_;
  int N_, K_;
  Eigen::MatrixXd start_;
  Eigen::VectorXd f_[kOut];
  Eigen::MatrixXd G_;
  Eigen::VectorXd h_;
  int R_ = 0;
};

}  // namespace

MpcSolution MpcSolver::closed_form(const MpcProblem& p, const Condensed& c) const {
  MpcSolution s;
  s.mu.resize(kOut, c.N);
  for (int i = 0; i < kOut; ++i) {
    const Eigen::VectorXd f = linear_term(c, p, i, config_.slack_weight);
    s.mu.row(i) = (i == p.equality_output ? c.llt_eq.solve(-f) : c.llt.solve(-f)).transpose();
  }
  s.status = MpcStatus::ClosedForm;
  finish(s, p, c, config_.slack_weight, P_eps_);
  return s;
}

MpcSolution MpcSolver::ipopt(const MpcProblem& p, const Condensed& c, const MpcSolution& start, int constrained_steps) {
  Ipopt::SmartPtr<CoupledQp> nlp = new CoupledQp(p, c, config_.slack_weight, start.mu, constrained_steps);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& o = *app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("hessian_constant", "yes");
  o.SetStringValue("jac_c_constant", "yes");
  o.SetStringValue("jac_d_constant", "yes");
  o.SetStringValue("mehrotra_algorithm", "yes");
  o.SetIntegerValue("max_iter", config_.ipopt_max_iter);
  o.SetNumericValue("tol", 1e-9);
  o.SetNumericValue("bound_relax_factor", 0);
  MpcSolution s;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    s.status = MpcStatus::Fallback;
  } else {
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
    s.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
    s.status = st == Ipopt::Solve_Succeeded              ? MpcStatus::IpoptOptimal
               : st == Ipopt::Solved_To_Acceptable_Level ? MpcStatus::IpoptAcceptable
                                                         : MpcStatus::Fallback;
  }
  s.mu = nlp->result;
  if (s.status == MpcStatus::Fallback || !s.mu.allFinite()) {
    // Bounded fallback: the closed-form first input with its torques clipped to the limit.
    s.status = MpcStatus::Fallback;
    s.mu = start.mu;
    const Eigen::Matrix<double, 6, 1> u = (p.A0 * start.mu.col(0) + p.b0).cwiseMax(-p.u_max).cwiseMin(p.u_max);
    s.mu.col(0) = p.A0.partialPivLu().solve(u - p.b0);
  }
  finish(s, p, c, config_.slack_weight, P_eps_);
  return s;
}

MpcSolution MpcSolver::first_step_qp(const MpcProblem& p, const Condensed& c, const MpcSolution& un) const {
  // With the inequalities at k = 0 only, minimising each output's cost over mu_1..mu_{N-1}
  // leaves 1/2 w_i (mu0_i - mu0_i*)^2 with w_i = 1 / (H_i^-1)_00, and the optimum moves along
  // d_i = H_i^-1 e_0 (exact). The 6-variable QP min 1/2 (x - x*)' W (x - x*), G x <= h is solved
  // in its dual (lambda >= 0) by Hildreth's coordinate ascent.
  Eigen::MatrixXd G;
  Eigen::VectorXd h;
  p.inequalities(G, h);
  Eigen::Matrix<double, 6, 1> w, xs = un.mu.col(0);
  std::array<Eigen::VectorXd, kOut> d;
  for (int i = 0; i < kOut; ++i) {
    const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(c.N, 0);
    d[i] = i == p.equality_output ? c.llt_eq.solve(e0) : c.llt.solve(e0);
    w(i) = 1 / d[i](0);
  }
  const Eigen::MatrixXd GW = G * w.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd P = GW * G.transpose();
  const Eigen::VectorXd r = h - G * xs;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(G.rows());
  int it = 0;
  for (; it < config_.dual_max_iterations; ++it) {
    double change = 0;
    for (int j = 0; j < G.rows(); ++j) {
      if (P(j, j) <= 0) continue;
      const double l = std::max(0.0, lambda(j) - (P.row(j).dot(lambda) + r(j)) / P(j, j));
      change = std::max(change, std::abs(l - lambda(j)) * P(j, j));
      lambda(j) = l;
    }
    if (change < 1e-10) break;
  }
  MpcSolution s = un;
  const Eigen::Matrix<double, 6, 1> x = xs - GW.transpose() * lambda;
  for (int i = 0; i < kOut; ++i) s.mu.row(i) += (d[i] * (w(i) * (x(i) - xs(i)))).transpose();
  s.status = MpcStatus::FirstStepQp;
  s.iterations = it;
  finish(s, p, c, config_.slack_weight, P_eps_);
  // finish() measures every k; only k = 0 is constrained here.
  s.max_violation = (G * s.mu.col(0) - h).maxCoeff();
  if (!s.mu.allFinite() || s.max_violation > 1e-3) {  // infeasible: clip the torques
    s.mu = un.mu;
    const Eigen::Matrix<double, 6, 1> u = (p.A0 * un.mu.col(0) + p.b0).cwiseMax(-p.u_max).cwiseMin(p.u_max);
    s.mu.col(0) = p.A0.partialPivLu().solve(u - p.b0);
    s.status = MpcStatus::Fallback;
    finish(s, p, c, config_.slack_weight, P_eps_);
  }
  return s;
}

MpcSolution MpcSolver::solve(const MpcProblem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  MpcProblem p = problem;
  p.horizon = std::clamp(p.horizon, 1, config_.max_horizon);
  const Condensed& c = condensed(p.horizon, p.last_step);
  MpcSolution s = closed_form(p, c);
  if (!config_.bounds_all_steps) {
    Eigen::MatrixXd G;
    Eigen::VectorXd h;
    p.inequalities(G, h);
    if ((G * s.mu.col(0) - h).maxCoeff() > config_.bound_tolerance) {
      const MpcSolution un = s;
      s = first_step_qp(p, c, un);
      if (s.status == MpcStatus::Fallback && p.torsional > 0) {  // the yaw limit cannot hold with the others: without it
        MpcProblem relaxed = p;
        relaxed.torsional = 0;
        s = first_step_qp(relaxed, c, un);
        s.yaw_limit_dropped = true;
      }
    }
  } else if (s.max_violation > config_.bound_tolerance) {
    s = ipopt(p, c, s, c.N);
  }
  s.solve_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

MpcSolution MpcSolver::solve_closed_form(const MpcProblem& problem, bool* needs_ipopt) {
  const auto t0 = std::chrono::steady_clock::now();
  MpcProblem p = problem;
  p.horizon = std::clamp(p.horizon, 1, config_.max_horizon);
  const Condensed& c = condensed(p.horizon, p.last_step);
  MpcSolution s = closed_form(p, c);
  *needs_ipopt = s.max_violation > config_.bound_tolerance;
  if (*needs_ipopt) {
    // Until Ipopt's answer arrives: the closed-form first input with its torques clipped.
    const Eigen::Matrix<double, 6, 1> u = (p.A0 * s.mu.col(0) + p.b0).cwiseMax(-p.u_max).cwiseMin(p.u_max);
    s.mu.col(0) = p.A0.partialPivLu().solve(u - p.b0);
    s.status = MpcStatus::Fallback;
    finish(s, p, c, config_.slack_weight, P_eps_);
  }
  s.solve_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

MpcSolution MpcSolver::solve_with_ipopt(const MpcProblem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  MpcProblem p = problem;
  p.horizon = std::clamp(p.horizon, 1, config_.max_horizon);
  const Condensed& c = condensed(p.horizon, p.last_step);
  MpcSolution start;
  start.mu = Eigen::MatrixXd::Zero(kOut, c.N);
  MpcSolution s = ipopt(p, c, start, c.N);
  s.solve_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

MpcSolution MpcSolver::solve_first_step_with_ipopt(const MpcProblem& problem) {
  MpcProblem p = problem;
  p.horizon = std::clamp(p.horizon, 1, config_.max_horizon);
  const Condensed& c = condensed(p.horizon, p.last_step);
  MpcSolution start;
  start.mu = Eigen::MatrixXd::Zero(kOut, c.N);
  MpcSolution s = ipopt(p, c, start, 1);
  Eigen::MatrixXd G;
  Eigen::VectorXd h;
  p.inequalities(G, h);
  s.max_violation = (G * s.mu.col(0) - h).maxCoeff();  // only k = 0 is constrained
  return s;
}

}  // namespace pivot
