#include "pivot/controller/walking_controller.hpp"

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace pivot {

void ControllerConfig::validate() const {
  gait.validate();
  mpc.validate();
  if (qp_period_ticks < 1) throw std::invalid_argument("controller 'qp_period_ticks' must be >= 1");
  if (!(tick_s > 0)) throw std::invalid_argument("controller 'tick_s' must be > 0");
  if (!(fz_min >= 0)) throw std::invalid_argument("controller 'fz_min' must be >= 0");
  if (!(friction > 0)) throw std::invalid_argument("controller 'friction' must be > 0");
  if (!(torsional_friction >= 0)) throw std::invalid_argument("controller 'torsional_friction' must be >= 0");
}

struct MpcStage::Worker {
  explicit Worker(const MpcConfig& c) : solver(c), thread([this] { run(); }) {}
  ~Worker() {
    {
      std::lock_guard<std::mutex> l(m);
      stop = true;
    }
    cv.notify_all();
    thread.join();
  }
  void post(const MpcProblem& p, double time, unsigned step) {
    {
      std::lock_guard<std::mutex> l(m);
      pending = p;
      pending_time = time;
      pending_step = step;
      has_pending = true;
    }
    cv.notify_all();
  }
  // The newest finished answer (once).
  bool take(MpcSolution& s, double& time, unsigned& step) {
    std::lock_guard<std::mutex> l(m);
    if (!has_result) return false;
    s = result;
    time = result_time;
    step = result_step;
    has_result = false;
    return true;
  }
  void run() {
    std::unique_lock<std::mutex> l(m);
    for (;;) {
      cv.wait(l, [this] { return stop || has_pending; });
      if (stop) return;
      const MpcProblem p = pending;
      const double t = pending_time;
      const unsigned st = pending_step;
      has_pending = false;
      l.unlock();
      const MpcSolution s = solver.solve(p);
      l.lock();
      result = s;
      result_time = t;
      result_step = st;
      has_result = true;
    }
  }
  MpcSolver solver;
  std::mutex m;
  std::condition_variable cv;
  bool stop = false, has_pending = false, has_result = false;
  MpcProblem pending;
  MpcSolution result;
  double pending_time = 0, result_time = 0;
  unsigned pending_step = 0, result_step = 0;
  std::thread thread;
};

MpcStage::MpcStage(const BipedModel& model, const ControllerConfig& config) : model_(model), config_(config), mpc_(config.mpc) {
  config_.validate();
  if (config_.async_qp) worker_ = std::make_unique<Worker>(config_.mpc);
}

MpcStage::~MpcStage() = default;

GaitPlan GaitPlannerStage::update(double time, unsigned step_index, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  if (!started_ || step_index != step_index_) {
    start_ = WalkingController::step_start_of(model_, time, q);
    step_index_ = step_index;
    started_ = true;
  }
  return plan_of_sample(model_, gait_, start_, time, q, qd);
}

GaitPlan plan_of_sample(const BipedModel& model, const GaitParameters& gait, const StepStart& start, double time, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd) {
  PlannerState s = WalkingController::planner_state(model, q, qd);
  s.t = time;
  return plan_step(gait, model.params().gravity, start, s);
}

PlannerState WalkingController::planner_state(const BipedModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const Eigen::Vector3d c = model.com<double>(q);
  const Eigen::Vector3d L = model.angular_momentum<double>(q, qd) / model.total_mass();
  return {c.x(), c.y(), L.x(), L.y()};
}

StepStart WalkingController::step_start_of(const BipedModel& model, double time, const Eigen::VectorXd& q) {
  const Eigen::Vector3d c = model.com<double>(q);
  const Eigen::Vector3d s = model.swing_foot<double>(q);
  return {.xc_plus = c.x(), .xs_plus = s.x(), .ys_plus = s.y(), .zs_plus = s.z(), .zc_plus = c.z(), .t_start = time};
}

MpcProblem MpcStage::mpc_problem(const OutputDynamics& o, const GaitPlan& plan) const {
  MpcProblem p;
  p.y = o.y;
  p.y_dot = o.y_dot;
  // N = ceil(T / dT); the last interval is shortened so the horizon ends at T exactly.
  p.horizon = std::max(1, static_cast<int>(std::ceil(plan.T / config_.mpc.dt - 1e-9)));
  p.last_step = plan.T - (p.horizon - 1) * config_.mpc.dt;
  p.equality_output = 3;
  p.equality_target = plan.zc_dot_target;
  // u = A0 mu + b0 from [PA eq. 31].
  const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(o.LgLf);
  p.A0 = lu.inverse();
  p.b0 = -lu.solve(o.Lf2);
  p.u_max = config_.gait.u_max;
  if (config_.contact_constraints) {
    // f = F_u u + f_0 with u = A0 mu + b0.
    p.contact = true;
    p.F_mu = o.F_u * p.A0;
    p.f_0 = o.F_u * p.b0 + o.f_0;
    p.fz_min = config_.fz_min;
    p.friction = config_.friction;
    // m_n = Mn_u u + mn_0 with u = A0 mu + b0.
    p.torsional = config_.torsional_friction;
    p.M_mu = o.Mn_u * p.A0;
    p.m_0 = (o.Mn_u * p.b0)(0) + o.mn_0;
  }
  return p;
}

OutputDynamics MpcStage::outputs_of(const GaitPlan& plan, const StepStart& start, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& qd) const {
  return config_.exact_lie_derivatives ? output_dynamics_exact(model_, config_.gait, start, q, qd) : output_dynamics(model_, plan, q, qd);
}

void MpcStage::apply_torque_law(ControlStep& out) const {
  out.u = feedback_linearization(out.outputs, out.mu);  // [PA eq. 31]
  const double lim = config_.gait.u_max;
  if (!out.u.allFinite()) {
    out.u.setZero();
    out.clamped = true;
  } else if (out.u.cwiseAbs().maxCoeff() > lim) {
    out.u = out.u.cwiseMax(-lim).cwiseMin(lim);
    out.clamped = true;
  }
}

ControlStep MpcStage::update(double time, unsigned step_index, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const GaitPlan& plan,
                             const StepStart& start, double step_t_start) {
  if (!started_ || step_index != step_index_) {
    step_index_ = step_index;
    started_ = true;
    step_first_time_ = time;
    next_qp_ = 0;  // re-solve at the first tick of every step
  }
  ControlStep out;
  out.plan = plan;
  out.outputs = outputs_of(plan, start, q, qd);
  if (worker_) {  // a finished Ipopt answer for this step replaces the clipped closed form
    MpcSolution s;
    double t;
    unsigned st;
    if (worker_->take(s, t, st) && st == step_index_ && t >= solve_time_) {
      last_ = s;
      solve_time_ = t;
    }
  }
  // The sample's number in the step, from the step's first sample as the plan has it (the
  // same for every lane that planned from it; within 0.1 s before the first this stage took,
  // never a previous step's), else as this stage took it.
  const bool planned = std::isfinite(step_t_start) && step_t_start <= time + 0.5 * config_.tick_s && step_t_start >= step_first_time_ - 0.1;
  const double t0 = planned ? step_t_start : step_first_time_;
  const long sample = std::lround((time - t0) / config_.tick_s);
  if (sample >= next_qp_) {
    next_qp_ = (std::max(sample, 0L) / config_.qp_period_ticks + 1) * config_.qp_period_ticks;
    const MpcProblem problem = mpc_problem(out.outputs, out.plan);
    if (worker_) {
      bool needs_ipopt = false;
      last_ = mpc_.solve_closed_form(problem, &needs_ipopt);
      if (needs_ipopt) worker_->post(problem, time, step_index_);
    } else {
      last_ = mpc_.solve(problem);
    }
    solve_time_ = time;
    out.solved = true;
  }
  out.mpc = last_;
  // Hold the QP's input sequence between solves: mu_k for the k-th interval of dT.
  const int k = std::clamp(static_cast<int>((time - solve_time_) / config_.mpc.dt), 0, static_cast<int>(last_.mu.cols()) - 1);
  out.mu = last_.mu.col(k);
  apply_torque_law(out);
  return out;
}

ControlStep MpcStage::first_tick(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const GaitPlan& plan, const StepStart& start) {
  ControlStep out;
  out.plan = plan;
  out.outputs = outputs_of(plan, start, q, qd);
  out.mpc = mpc_.solve(mpc_problem(out.outputs, out.plan));  // the QP at once: a step's first tick solves it
  out.solved = true;
  out.mu = out.mpc.mu.col(0);
  apply_torque_law(out);
  return out;
}

}  // namespace pivot
