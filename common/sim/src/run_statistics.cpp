#include "pivot/sim/run_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <cstdio>
#include <ostream>
#include <sstream>

namespace pivot {

RunStatistics::RunStatistics(const GaitParameters& gait, double friction_coefficient) : gait_(gait), mu_(friction_coefficient) {}

void RunStatistics::add_tick(const TickRecord& r) {
  ++ticks_;
  const double u = r.u.cwiseAbs().maxCoeff();
  max_u_ = std::max(max_u_, u);
  step_max_u_ = std::max(step_max_u_, u);
  const FootContact& st = r.feet[r.stance == Leg::Right ? 0 : 1];
  const double fn = st.normal_force();  // along the ground's normal (terrain.yaml's slopes)
  // The force of the first step is not defined yet, and the tick that ends at an impact
  // reports the impact impulse over the tick (the new foot at touchdown), not a
  // contact force of either stance: both are left out of the contact statistics.
  const bool impact_tick = have_tick_step_ && r.step != tick_step_;
  tick_step_ = r.step;
  have_tick_step_ = true;
  if (r.t > 0 && !impact_tick) {
    min_fn_ = std::min(min_fn_, fn);
    if (fn > 0) max_ratio_ = std::max(max_ratio_, st.tangential_force() / fn);
    if (st.contact && fn > 50) max_yaw_ratio_ = std::max(max_yaw_ratio_, std::abs(st.yaw_moment) / fn);
  }
  const double dt = ticks_ > 1 ? std::max(0.0, r.t - last_t_) : 0.0;
  last_t_ = r.t;
  for (const FootContact& f : r.feet)
    if (f.contact) slip_m_ += f.velocity.head<2>().norm() * dt;
  if (!r.feet[r.stance == Leg::Right ? 0 : 1].contact) stance_off_s_ += dt;
  work_j_ += (r.u.array() * r.state.qd.tail<kNumActuated>().array()).abs().sum() * dt;  // u_i drives q_{2+i}
  if (!r.feet[0].contact && !r.feet[1].contact) airborne_s_ += dt;
  if (r.control.solved)
    add_qp_solve(r.control.mpc.solve_time_us, r.control.mpc.status, r.control.mpc.slack, r.control.mpc.yaw_limit_dropped);
  if (!have_start_) {
    com_start_ = r.figure[7];
    t_start_ = r.t;
    have_start_ = true;
  }
  com_end_ = r.figure[7];
  t_end_ = r.t;
}

RunOutcome outcome_of(const Plant& plant) {
  const Plant::CoulombCounts c = plant.coulomb_counts();
  return {plant.step_index(), plant.time(), plant.fallen(), plant.fall_reason(), plant.clamped_count(), c.resolved, c.unresolved};
}

void RunStatistics::add_qp_solve(double solve_time_us, MpcStatus status, double slack, bool yaw_limit_dropped) {
  qp_ms_.add(solve_time_us * 1e-3);
  if (yaw_limit_dropped) ++yaw_limit_dropped_;
  if (status == MpcStatus::Fallback)
    ++fallbacks_;
  else if (status != MpcStatus::ClosedForm)
    ++bounded_solves_;
  slack_max_ = std::max(slack_max_, std::abs(slack));
}

void RunStatistics::add_impact(const Plant& plant, const BipedModel& model) {
  add_impact(plant.step_index(), plant.time(), plant.state(), plant.frame().origin, model);
}

void RunStatistics::add_impact(unsigned index, double t, const CanonicalState& s, const Eigen::Vector3d& pivot, const BipedModel& model) {
  StepRecord st;
  st.index = index;
  st.t = t;
  const Eigen::Vector3d c = model.com<double>(s.q);
  const Eigen::Vector3d L = model.angular_momentum<double>(s.q, s.qd) / model.total_mass();
  st.xc = c.x();
  st.yc = c.y();
  st.lx = L.x();
  st.ly = L.y();
  st.pivot = pivot;
  st.max_abs_u = step_max_u_;
  step_max_u_ = 0;
  if (!steps_.empty()) {
    st.period = st.t - steps_.back().t;
    st.length = (st.pivot - steps_.back().pivot).head<2>().norm();
  }
  steps_.push_back(st);
}

namespace {
template <class F>
std::vector<double> last_values(const std::vector<StepRecord>& s, std::size_t n, F f) {
  std::vector<double> v;
  for (std::size_t i = s.size() > n ? s.size() - n : 0; i < s.size(); ++i) v.push_back(f(s[i]));
  return v;
}
double mean(const std::vector<double>& v) { return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
// The first step has no period or length yet (0): leave it out.
double mean_nonzero(std::vector<double> v) {
  v.erase(std::remove(v.begin(), v.end(), 0.0), v.end());
  return mean(v);
}
}  // namespace

double RunStatistics::qp_percentile_ms(double p) const { return qp_ms_.percentile(p); }

double RunStatistics::step_period_cv(std::size_t last) const {
  std::vector<double> v = last_values(steps_, last, [](const StepRecord& s) { return s.period; });
  if (!v.empty() && steps_.size() <= last) v.erase(v.begin());  // the first record has no period
  if (v.size() < 2) return 0;
  const double m = mean(v);
  double var = 0;
  for (double x : v) var += (x - m) * (x - m);
  return std::sqrt(var / (v.size() - 1)) / m;
}

double RunStatistics::postimpact_xc_err(std::size_t last) const {
  return mean(last_values(steps_, last, [&](const StepRecord& s) { return std::abs(s.xc - gait_.x_star); }));
}

double RunStatistics::postimpact_ly_err_rel(std::size_t last) const {
  return mean(last_values(steps_, last, [&](const StepRecord& s) { return std::abs(s.ly - gait_.Ly_star) / gait_.Ly_star; }));
}

double RunStatistics::mean_speed() const {
  const double dt = t_end_ - t_start_;
  return dt > 0 ? (com_end_ - com_start_).head<2>().norm() / dt : 0;
}

double RunStatistics::cost_of_transport() const {
  const double d = (com_end_ - com_start_).head<2>().norm();
  return mass_kg_ > 0 && d > 1e-6 ? work_j_ / (mass_kg_ * gravity_ * d) : std::numeric_limits<double>::quiet_NaN();
}

nlohmann::ordered_json RunStatistics::summary(const RunOutcome& plant, double wall_seconds) const {
  const unsigned steps = plant.steps;
  nlohmann::ordered_json j;
  j["steps"] = steps;
  j["sim_seconds"] = plant.sim_seconds;
  j["fallen"] = plant.fallen;
  j["fall_reason"] = plant.fall_reason;
  j["mean_speed_mps"] = mean_speed();
  j["max_abs_torque_nm"] = max_u_;
  j["torque_limit_nm"] = gait_.u_max;
  j["min_normal_force_n"] = min_fn_ < 1e299 ? min_fn_ : 0;
  j["max_friction_ratio"] = max_ratio_;
  j["friction_coefficient"] = mu_;
  j["contact"] = contact_;
  j["slip_distance_m"] = slip_m_;
  j["joint_work_j"] = work_j_;
  if (const double cot = cost_of_transport(); std::isfinite(cot)) j["cost_of_transport"] = cot;
  j["stance_foot_off_ground_s"] = stance_off_s_;
  j["airborne_s"] = airborne_s_;
  j["max_yaw_moment_ratio_m"] = max_yaw_ratio_;
  j["step_period_cv"] = step_period_cv(50);
  j["mean_step_period_s"] = mean_nonzero(last_values(steps_, 50, [](const StepRecord& s) { return s.period; }));
  j["mean_step_length_m"] = mean_nonzero(last_values(steps_, 50, [](const StepRecord& s) { return s.length; }));
  j["postimpact_xc_err_m"] = postimpact_xc_err(50);
  j["postimpact_Ly_err_rel"] = postimpact_ly_err_rel(50);
  j["qp_solves"] = qp_ms_.count();
  j["qp_bounded_solves"] = bounded_solves_;
  j["qp_fallbacks"] = fallbacks_;
  j["qp_yaw_limit_dropped"] = yaw_limit_dropped_;
  j["qp_solve_ms_p50"] = qp_percentile_ms(50);
  j["qp_solve_ms_p99"] = qp_percentile_ms(99);
  j["qp_solve_ms_max"] = qp_percentile_ms(100);
  j["qp_slack_max"] = slack_max_;
  j["clamped_commands"] = plant.clamped_commands;
  j["coulomb_resolved_ticks"] = plant.coulomb_resolved_ticks;
  j["coulomb_unresolved_ticks"] = plant.coulomb_unresolved_ticks;
  j["real_time_factor"] = wall_seconds > 0 ? plant.sim_seconds / wall_seconds : 0;
  return j;
}

void write_recording_header(std::ostream& f) {
  f << "t,step,stance";
  for (int i = 1; i <= 8; ++i) f << ",q" << i;
  for (int i = 1; i <= 8; ++i) f << ",qd" << i;
  f << ",xc,yc,zc,xc_dot,yc_dot,zc_dot,Lx,Ly,Lz,Fx,Fy,Fz";
  for (int i = 1; i <= 6; ++i) f << ",u" << i;
  for (int i = 1; i <= 6; ++i) f << ",y" << i;
  f << ",T,xL,yL,yc_star,zc_dot_target,qp_solved,qp_ms,qp_status,qp_N,qp_slack";
  const char* pts[kFigurePoints] = {"stance_foot", "stance_knee", "stance_hip", "swing_hip",
                                    "swing_knee",  "swing_foot",  "torso_top",  "com"};
  for (const char* p : pts) f << ',' << p << "_x," << p << "_y," << p << "_z";
  for (int i = 1; i <= 6; ++i) f << ",yd" << i;
  for (int i = 1; i <= 6; ++i) f << ",mu" << i;
  f << ",qp_fz,stance_fn,swing_fn";
  f << '\n';
}

void write_recording_row(std::ostream& f, const TickRecord& r) {
  char buf[64];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.7g", v);
    f << buf;
  };
  std::snprintf(buf, sizeof buf, "%.4f,%u,%d", r.t, r.step, r.stance == Leg::Right ? 0 : 1);
  f << buf;
  for (int i = 0; i < 8; ++i) put(r.state.q(i));
  for (int i = 0; i < 8; ++i) put(r.state.qd(i));
  for (int i = 0; i < 3; ++i) put(r.com(i));
  for (int i = 0; i < 3; ++i) put(r.com_vel(i));
  for (int i = 0; i < 3; ++i) put(r.L(i));
  for (int i = 0; i < 3; ++i) put(r.pivot_force(i));
  for (int i = 0; i < 6; ++i) put(r.u(i));
  for (int i = 0; i < 6; ++i) put(r.control.outputs.y(i));
  const GaitPlan& p = r.control.plan;
  put(p.T);
  put(p.xL_minus);
  put(p.yL_minus);
  put(p.yc_star);
  put(p.zc_dot_target);
  put(r.control.solved);
  put(r.control.solved ? r.control.mpc.solve_time_us * 1e-3 : 0);
  put(static_cast<int>(r.control.mpc.status));
  put(r.control.mpc.horizon);
  put(r.control.mpc.slack);
  for (const auto& pt : r.figure) {
    put(pt.x());
    put(pt.y());
    put(pt.z());
  }
  for (int i = 0; i < 6; ++i) put(r.control.outputs.y_dot(i));
  for (int i = 0; i < 6; ++i) put(r.control.mu(i));
  put(r.control.mpc.force0.z());
  const int stance = r.stance == Leg::Right ? 0 : 1;
  put(r.feet[stance].normal_force());
  put(r.feet[1 - stance].normal_force());
  f << '\n';
}

std::array<Eigen::Vector3d, kFigurePoints> figure_points(const BipedModel& model, const StanceFrame& f, const Eigen::VectorXd& q) {
  const ChainPose<double> p = model.pose<double>(q);
  const RobotParameters& rp = model.params();
  const Eigen::Vector3d pts[kFigurePoints] = {
      Eigen::Vector3d::Zero(),
      p.origin[2],
      p.origin[3],
      p.origin[5],
      p.origin[7],
      chain_point(p, 7, model.swing_foot_local()),
      p.origin[4] + p.R[4] * Eigen::Vector3d(0, rp.hip_half_width, rp.torso_com_height + rp.torso_box.z() / 2),
      model.com<double>(q)};
  std::array<Eigen::Vector3d, kFigurePoints> out;
  for (int i = 0; i < kFigurePoints; ++i) out[i] = f.point_to_world(pts[i]);
  return out;
}

}  // namespace pivot
