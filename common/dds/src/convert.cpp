#include "pivot/dds/convert.hpp"

#include <algorithm>
#include <cmath>

#include "pivot/dds/dds.hpp"

namespace pivot::dds {
namespace {

Eigen::Vector3d vec(const pivot_msg_Vector3& v) { return {v.x, v.y, v.z}; }
pivot_msg_Vector3 vec(const Eigen::Vector3d& e) { return {e.x(), e.y(), e.z()}; }

}  // namespace

SensorSample from_msg(const pivot_msg_SensorState& m) {
  SensorSample s;
  for (int i = 0; i < kNumActuated; ++i) {
    s.joint_position(i) = m.joint_position[i];
    s.joint_velocity(i) = m.joint_velocity[i];
    s.joint_torque(i) = m.joint_torque[i];
  }
  s.imu_orientation = Eigen::Quaterniond(m.imu_orientation.w, m.imu_orientation.x, m.imu_orientation.y, m.imu_orientation.z);
  s.imu_angular_velocity = vec(m.imu_angular_velocity);
  s.imu_linear_acceleration = vec(m.imu_linear_acceleration);
  for (int k = 0; k < 2; ++k) {
    s.foot_contact[k] = m.foot_contact[k];
    s.foot_normal_force[k] = m.foot_normal_force[k];
  }
  return s;
}

pivot_msg_SensorState to_msg(const SensorSample& s, std::uint64_t seq, std::int64_t stamp_ns) {
  pivot_msg_SensorState m{};
  m.seq = seq;
  m.stamp_ns = stamp_ns;
  for (int i = 0; i < kNumActuated; ++i) {
    m.joint_position[i] = s.joint_position(i);
    m.joint_velocity[i] = s.joint_velocity(i);
    m.joint_torque[i] = s.joint_torque(i);
  }
  m.imu_orientation = {s.imu_orientation.w(), s.imu_orientation.x(), s.imu_orientation.y(), s.imu_orientation.z()};
  m.imu_angular_velocity = vec(s.imu_angular_velocity);
  m.imu_linear_acceleration = vec(s.imu_linear_acceleration);
  for (int k = 0; k < 2; ++k) {
    m.foot_contact[k] = s.foot_contact[k];
    m.foot_normal_force[k] = s.foot_normal_force[k];
  }
  return m;
}

JointCommandSample from_msg(const pivot_msg_JointCommand& m) {
  JointCommandSample c;
  c.seq = m.seq;
  c.sensor_seq = m.sensor_seq;
  c.stamp_ns = m.stamp_ns;
  c.raw_mode = raw_enum(m.mode);
  switch (c.raw_mode) {
    case pivot_msg_MODE_TORQUE: c.mode = CommandMode::Torque; break;
    case pivot_msg_MODE_DAMPING: c.mode = CommandMode::Damping; break;
    case pivot_msg_MODE_ZERO: c.mode = CommandMode::Zero; break;
    default: c.mode = CommandMode::Unknown;
  }
  for (int i = 0; i < kNumActuated; ++i) c.torque(i) = m.torque[i];
  c.damping_gain = m.damping_gain;
  c.sender = std::string(m.sender, strnlen(m.sender, sizeof m.sender));
  if (m.has_impact_torque) {
    JointVector t;
    for (int i = 0; i < kNumActuated; ++i) t(i) = m.impact_torque[i];
    c.impact_torque = t;
  }
  return c;
}

pivot_msg_JointCommand to_msg(const JointCommandSample& c) {
  pivot_msg_JointCommand m{};
  m.seq = c.seq;
  m.sensor_seq = c.sensor_seq;
  m.stamp_ns = c.stamp_ns;
  switch (c.mode) {
    case CommandMode::Torque: m.mode = pivot_msg_MODE_TORQUE; break;
    case CommandMode::Damping: m.mode = pivot_msg_MODE_DAMPING; break;
    case CommandMode::Zero: m.mode = pivot_msg_MODE_ZERO; break;
    case CommandMode::Unknown: m.mode = static_cast<pivot_msg_CommandMode>(c.raw_mode); break;
  }
  for (int i = 0; i < kNumActuated; ++i) m.torque[i] = c.torque(i);
  m.damping_gain = c.damping_gain;
  set_string(m.sender, c.sender);
  m.has_impact_torque = c.impact_torque.has_value();
  if (c.impact_torque)
    for (int i = 0; i < kNumActuated; ++i) m.impact_torque[i] = (*c.impact_torque)(i);
  return m;
}

RobotStateSample from_msg(const pivot_msg_RobotState& m) {
  RobotStateSample s;
  s.sensor_seq = m.sensor_seq;
  s.stamp_ns = m.stamp_ns;
  s.stance = leg_from_msg(m.stance);
  s.step_index = m.step_index;
  for (int i = 0; i < kNumQ; ++i) {
    s.q(i) = m.q[i];
    s.qd(i) = m.qd[i];
    s.q_std(i) = m.q_std[i];
    s.qd_std(i) = m.qd_std[i];
  }
  s.com = vec(m.com_stance);
  s.com_velocity = vec(m.com_velocity_stance);
  s.angular_momentum = vec(m.angular_momentum);
  s.valid = m.valid;
  return s;
}

pivot_msg_RobotState to_msg(const RobotStateSample& s) {
  pivot_msg_RobotState m{};
  m.sensor_seq = s.sensor_seq;
  m.stamp_ns = s.stamp_ns;
  m.stance = leg_to_msg(s.stance);
  m.step_index = s.step_index;
  for (int i = 0; i < kNumQ; ++i) {
    m.q[i] = s.q(i);
    m.qd[i] = s.qd(i);
    m.q_std[i] = s.q_std(i);
    m.qd_std[i] = s.qd_std(i);
  }
  m.com_stance = vec(s.com);
  m.com_velocity_stance = vec(s.com_velocity);
  m.angular_momentum = vec(s.angular_momentum);
  m.valid = s.valid;
  return m;
}

std::optional<std::string> robot_state_problem(const pivot_msg_RobotState& m) {
  for (int i = 0; i < kNumQ; ++i)
    if (!std::isfinite(m.q[i]) || !std::isfinite(m.qd[i])) return "non-finite q or qd";
  if (raw_enum(m.stance) != pivot_msg_LEG_RIGHT && raw_enum(m.stance) != pivot_msg_LEG_LEFT) return "unknown stance leg";
  if (!m.valid) return "estimate marked invalid";
  return std::nullopt;
}

GaitParameters from_msg(const pivot_msg_GaitParameters& m, GaitParameters base) {
  base.z0 = m.z0;
  base.x_star = m.x_star;
  base.yc_d = m.yc_d;
  base.Ly_star = m.Ly_star;
  base.Ly_minus = m.Ly_minus;
  base.Lx_d = m.Lx_d;
  base.rho = m.rho;
  base.zs_max = m.zs_max;
  base.u_max = m.u_max;
  return base;
}

pivot_msg_GaitParameters to_msg(const GaitParameters& g) {
  return {g.z0, g.x_star, g.yc_d, g.Ly_star, g.Ly_minus, g.Lx_d, g.rho, g.zs_max, g.u_max};
}

GaitReferenceSample from_msg(const pivot_msg_GaitReference& m, const GaitParameters& base) {
  GaitReferenceSample r;
  r.sensor_seq = m.sensor_seq;
  r.stamp_ns = m.stamp_ns;
  r.step_index = m.step_index;
  r.stance = leg_from_msg(m.stance);
  GaitPlan& p = r.plan;
  p.valid = true;
  p.T = m.time_to_impact;
  p.xL_minus = m.xL_minus;
  p.yL_minus = m.yL_minus;
  p.lx_minus = m.Lx_minus;
  p.yc_star = m.yc_star;
  p.xs_target = m.xs_target;
  p.ys_target = m.ys_target;
  p.zc_dot_target = m.zc_dot_target;
  p.xc_plus = m.xc_plus;
  r.start = {
      .xc_plus = m.xc_plus, .xs_plus = m.xs_plus, .ys_plus = m.ys_plus, .zs_plus = m.zs_plus, .zc_plus = m.zc_plus, .t_start = m.t_start};
  for (int i = 0; i < 4; ++i) {
    p.xs_d.k[i] = m.kx[i];
    p.ys_d.k[i] = m.ky[i];
  }
  for (int i = 0; i < 3; ++i) p.zs_d.k[i] = m.kz[i];
  for (int i = 0; i < 4; ++i) p.zc_d.k[i] = m.kc[i];
  p.x_end = m.x_end;
  p.swing_reach = m.swing_reach;
  p.descent_slope = m.descent_slope;
  r.params = from_msg(m.params, base);
  return r;
}

pivot_msg_GaitReference to_msg(const GaitReferenceSample& r) {
  pivot_msg_GaitReference m{};
  m.sensor_seq = r.sensor_seq;
  m.stamp_ns = r.stamp_ns;
  m.step_index = r.step_index;
  m.stance = leg_to_msg(r.stance);
  const GaitPlan& p = r.plan;
  m.time_to_impact = p.T;
  m.xL_minus = p.xL_minus;
  m.yL_minus = p.yL_minus;
  m.Lx_minus = p.lx_minus;
  m.yc_star = p.yc_star;
  m.xs_target = p.xs_target;
  m.ys_target = p.ys_target;
  m.zc_dot_target = p.zc_dot_target;
  m.xc_plus = p.xc_plus;
  m.xs_plus = r.start.xs_plus;
  m.ys_plus = r.start.ys_plus;
  m.zs_plus = r.start.zs_plus;
  m.zc_plus = r.start.zc_plus;
  m.t_start = r.start.t_start;
  for (int i = 0; i < 4; ++i) {
    m.kx[i] = p.xs_d.k[i];
    m.ky[i] = p.ys_d.k[i];
  }
  for (int i = 0; i < 3; ++i) m.kz[i] = p.zs_d.k[i];
  for (int i = 0; i < 4; ++i) m.kc[i] = p.zc_d.k[i];
  m.x_end = p.x_end;
  m.swing_reach = p.swing_reach;
  m.descent_slope = p.descent_slope;
  m.params = to_msg(r.params);
  return m;
}

std::optional<std::string> gait_reference_problem(const pivot_msg_GaitReference& r) {
  const double v[] = {r.time_to_impact, r.zc_dot_target, r.kx[0], r.kx[1], r.kx[2], r.kx[3], r.ky[0], r.ky[1], r.ky[2],
                      r.ky[3],          r.kz[0],         r.kz[1], r.kz[2], r.kc[0], r.kc[1], r.kc[2], r.kc[3], r.x_end};
  for (double x : v)
    if (!std::isfinite(x)) return "non-finite coefficients";
  if (!(r.swing_reach >= 0 && r.swing_reach <= 0.3)) return "swing_reach outside 0 .. 0.3 m";
  if (!(r.descent_slope >= 0 && r.descent_slope <= 10)) return "descent_slope outside 0 .. 10";
  // The step's start and parameters: the MPC evaluates every later sample's plan from them (step_start pairing).
  const double start[] = {r.xL_minus, r.yL_minus, r.Lx_minus, r.yc_star, r.xs_target, r.ys_target,
                          r.xc_plus,  r.xs_plus,  r.ys_plus,  r.zs_plus, r.zc_plus,   r.t_start};
  for (double x : start)
    if (!std::isfinite(x)) return "non-finite step start or targets";
  const pivot_msg_GaitParameters& g = r.params;
  const double params[] = {g.z0, g.x_star, g.yc_d, g.Ly_star, g.Ly_minus, g.Lx_d, g.rho, g.zs_max, g.u_max};
  for (double x : params)
    if (!std::isfinite(x)) return "non-finite gait parameters";
  if (!(r.time_to_impact >= 0 && r.time_to_impact < 5)) return "time to impact out of [0, 5) s";
  if (raw_enum(r.stance) != pivot_msg_LEG_RIGHT && raw_enum(r.stance) != pivot_msg_LEG_LEFT) return "unknown stance leg";
  return std::nullopt;
}

static_assert(sizeof(pivot_msg_GroundTruth::command_receipts) / sizeof(pivot_msg_CommandReceipt) == GroundTruthSample::kMaxCommandReceipts,
              "GroundTruth.idl's command_receipts and GroundTruthSample::kMaxCommandReceipts disagree");

pivot_msg_GroundTruth to_msg(const GroundTruthSample& g) {
  pivot_msg_GroundTruth m{};
  m.seq = g.seq;
  m.stamp_ns = g.stamp_ns;
  m.sim_time = g.sim_time;
  m.stance = leg_to_msg(g.stance);
  m.step_index = g.step_index;
  for (int i = 0; i < kNumQ; ++i) {
    m.q[i] = g.state.q(i);
    m.qd[i] = g.state.qd(i);
  }
  for (int l = 0; l < kNumLinks; ++l) {
    m.links[l].position = vec(g.bodies[l].p);
    const Eigen::Quaterniond qo(g.bodies[l].R);
    m.links[l].orientation = {qo.w(), qo.x(), qo.y(), qo.z()};
  }
  m.pivot_position = vec(g.frame.origin);
  m.stance_heading = g.frame.heading;
  m.com_position = vec(g.com);
  m.com_velocity = vec(g.com_velocity);
  m.com_stance = vec(g.com_stance);
  m.com_velocity_stance = vec(g.com_velocity_stance);
  m.angular_momentum = vec(g.angular_momentum);
  m.pivot_force = vec(g.pivot_force);
  for (int i = 0; i < kNumActuated; ++i) m.applied_torque[i] = g.applied_torque(i);
  m.clamped_commands = g.clamped_commands;
  m.rejected_commands = g.rejected_commands;
  m.fallen = g.fallen;
  set_string(m.fall_reason, g.fall_reason);
  const std::size_t n = std::min(g.command_receipts.size(), GroundTruthSample::kMaxCommandReceipts);
  for (std::size_t i = 0; i < n; ++i) m.command_receipts[i] = {g.command_receipts[i].sensor_seq, g.command_receipts[i].received_ns};
  m.command_receipt_count = static_cast<std::uint8_t>(n);
  m.command_receipts_dropped = g.command_receipts_dropped + (g.command_receipts.size() - n);
  m.late_command_ticks = g.late_command_ticks;
  m.backup_ticks = g.backup_ticks;
  set_string(m.command_source, g.command_source);
  m.source_switches = g.source_switches;
  m.max_switch_jump = g.max_switch_jump;
  m.max_lane_divergence = g.max_lane_divergence;
  m.damping_ticks = g.damping_ticks;
  m.estopped = g.estopped;
  for (int i = 0; i < 2; ++i) {
    m.feet[i].contact = g.feet[i].contact;
    m.feet[i].force = vec(g.feet[i].force);
    m.feet[i].velocity = vec(g.feet[i].velocity);
    m.feet[i].yaw_moment = g.feet[i].yaw_moment;
    m.feet[i].normal = vec(g.feet[i].normal);
  }
  set_string(m.contact_model, g.contact_model);
  return m;
}

std::vector<CommandReceipt> command_receipts(const pivot_msg_GroundTruth& m) {
  // The count comes from outside: never past the array.
  const std::size_t n = std::min<std::size_t>(m.command_receipt_count, GroundTruthSample::kMaxCommandReceipts);
  std::vector<CommandReceipt> r;
  r.reserve(n);
  for (std::size_t i = 0; i < n; ++i) r.push_back({m.command_receipts[i].sensor_seq, m.command_receipts[i].received_ns});
  return r;
}

GroundTruthSample from_msg(const pivot_msg_GroundTruth& m) {
  GroundTruthSample g;
  g.seq = m.seq;
  g.stamp_ns = m.stamp_ns;
  g.sim_time = m.sim_time;
  g.stance = leg_from_msg(m.stance);
  g.step_index = m.step_index;
  for (int i = 0; i < kNumQ; ++i) {
    g.state.q(i) = m.q[i];
    g.state.qd(i) = m.qd[i];
  }
  for (int l = 0; l < kNumLinks; ++l) {
    g.bodies[l].p = vec(m.links[l].position);
    const auto& o = m.links[l].orientation;
    g.bodies[l].R = Eigen::Quaterniond(o.w, o.x, o.y, o.z).normalized().toRotationMatrix();
  }
  g.frame.stance = g.stance;
  g.frame.origin = vec(m.pivot_position);
  g.frame.heading = m.stance_heading;
  g.com = vec(m.com_position);
  g.com_velocity = vec(m.com_velocity);
  g.com_stance = vec(m.com_stance);
  g.com_velocity_stance = vec(m.com_velocity_stance);
  g.angular_momentum = vec(m.angular_momentum);
  g.pivot_force = vec(m.pivot_force);
  for (int i = 0; i < kNumActuated; ++i) g.applied_torque(i) = m.applied_torque[i];
  g.clamped_commands = m.clamped_commands;
  g.rejected_commands = m.rejected_commands;
  g.fallen = m.fallen;
  g.fall_reason = m.fall_reason;
  g.command_receipts = command_receipts(m);
  g.command_receipts_dropped = m.command_receipts_dropped;
  g.late_command_ticks = m.late_command_ticks;
  g.backup_ticks = m.backup_ticks;
  g.command_source = m.command_source;
  g.source_switches = m.source_switches;
  g.max_switch_jump = m.max_switch_jump;
  g.max_lane_divergence = m.max_lane_divergence;
  g.damping_ticks = m.damping_ticks;
  g.estopped = m.estopped;
  for (int i = 0; i < 2; ++i) {
    g.feet[i].contact = m.feet[i].contact;
    g.feet[i].force = vec(m.feet[i].force);
    g.feet[i].velocity = vec(m.feet[i].velocity);
    g.feet[i].yaw_moment = m.feet[i].yaw_moment;
    g.feet[i].normal = vec(m.feet[i].normal);
  }
  g.contact_model = std::string(m.contact_model, strnlen(m.contact_model, sizeof m.contact_model));
  return g;
}

EStopSample from_msg(const pivot_msg_EStop& m) {
  EStopSample s;
  s.seq = m.seq;
  s.engage = m.engage;
  s.reason = m.reason;
  s.sender = m.sender;
  return s;
}

pivot_msg_EStop to_msg(const EStopSample& s) {
  pivot_msg_EStop m{};
  m.seq = s.seq;
  m.engage = s.engage;
  set_string(m.reason, s.reason);
  set_string(m.sender, s.sender);
  return m;
}

SimControlSample from_msg(const pivot_msg_SimControl& m) {
  SimControlSample c;
  c.seq = m.seq;
  c.raw_command = raw_enum(m.command);
  switch (c.raw_command) {
    case pivot_msg_SIM_RESET: c.command = SimCommand::Reset; break;
    case pivot_msg_SIM_PAUSE: c.command = SimCommand::Pause; break;
    case pivot_msg_SIM_RESUME: c.command = SimCommand::Resume; break;
    case pivot_msg_SIM_PUSH: c.command = SimCommand::Push; break;
    case pivot_msg_SIM_SET_CLOCK: c.command = SimCommand::SetClock; break;
    default: c.command = SimCommand::Unknown;
  }
  c.initial_state = std::string(m.initial_state, strnlen(m.initial_state, sizeof m.initial_state));
  c.push_force = vec(m.push_force);
  c.push_duration = m.push_duration;
  c.push_body = raw_enum(m.push_body);
  if (raw_enum(m.clock_mode) == pivot_msg_CLOCK_LOCKSTEP)
    c.lockstep = true;
  else if (raw_enum(m.clock_mode) == pivot_msg_CLOCK_REALTIME)
    c.lockstep = false;
  return c;
}

pivot_msg_SimControl to_msg(const SimControlSample& c) {
  pivot_msg_SimControl m{};
  m.seq = c.seq;
  switch (c.command) {
    case SimCommand::Reset: m.command = pivot_msg_SIM_RESET; break;
    case SimCommand::Pause: m.command = pivot_msg_SIM_PAUSE; break;
    case SimCommand::Resume: m.command = pivot_msg_SIM_RESUME; break;
    case SimCommand::Push: m.command = pivot_msg_SIM_PUSH; break;
    case SimCommand::SetClock: m.command = pivot_msg_SIM_SET_CLOCK; break;
    case SimCommand::Unknown: m.command = static_cast<pivot_msg_SimCommand>(c.raw_command); break;
  }
  set_string(m.initial_state, c.initial_state);
  m.push_force = vec(c.push_force);
  m.push_duration = c.push_duration;
  m.push_body = static_cast<pivot_msg_Body>(c.push_body);
  // The mode is read for SIM_SET_CLOCK only, but Cyclone refuses to write a sample holding a
  // value that is not an enumerator ("Bad Parameter"): any other command carries REALTIME. A
  // SetClock without a mode keeps the out-of-range value (an unknown mode, refused by the writer).
  if (c.lockstep)
    m.clock_mode = *c.lockstep ? pivot_msg_CLOCK_LOCKSTEP : pivot_msg_CLOCK_REALTIME;
  else
    m.clock_mode = c.command == SimCommand::SetClock ? static_cast<pivot_msg_ClockMode>(0xff) : pivot_msg_CLOCK_REALTIME;
  return m;
}

pivot_msg_MpcDiagnostics to_msg(const MpcSolution& s, std::uint64_t sensor_seq, std::int64_t stamp_ns) {
  pivot_msg_MpcDiagnostics d{};
  d.sensor_seq = sensor_seq;
  d.stamp_ns = stamp_ns;
  switch (s.status) {  // by name: the two enumerations need not keep the same order
    case MpcStatus::ClosedForm: d.status = pivot_msg_SOLVE_CLOSED_FORM; break;
    case MpcStatus::IpoptOptimal: d.status = pivot_msg_SOLVE_IPOPT_OPTIMAL; break;
    case MpcStatus::IpoptAcceptable: d.status = pivot_msg_SOLVE_IPOPT_ACCEPTABLE; break;
    case MpcStatus::Fallback: d.status = pivot_msg_SOLVE_FAILED_FALLBACK; break;
    case MpcStatus::FirstStepQp: d.status = pivot_msg_SOLVE_FIRST_STEP_QP; break;
  }
  d.solve_time_us = s.solve_time_us;
  d.iterations = static_cast<std::uint32_t>(s.iterations);
  d.horizon = static_cast<std::uint32_t>(s.horizon);
  d.slack = std::abs(s.slack);
  d.active_bounds = s.active_bounds;
  d.cost = s.cost;
  for (int i = 0; i < kNumActuated; ++i) d.mu[i] = s.mu0(i);
  d.yaw_limit_dropped = s.yaw_limit_dropped;
  return d;
}

}  // namespace pivot::dds
