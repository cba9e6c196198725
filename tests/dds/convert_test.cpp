// Message <-> library translators (pivot/dds/convert.hpp): every field survives a round trip
// both ways, and bad enumerators are kept visible.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "pivot/dds/convert.hpp"
#include "pivot/dds/dds.hpp"

using namespace pivot;
using namespace pivot::dds;

namespace {

std::mt19937 rng(3);
double r() { return std::uniform_real_distribution<double>(-10, 10)(rng); }

template <class T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

}  // namespace

TEST(Convert, SensorStateRoundTrip) {
  pivot_msg_SensorState m{};
  m.seq = 12345;
  m.stamp_ns = -77;
  for (int i = 0; i < 6; ++i) {
    m.joint_position[i] = r();
    m.joint_velocity[i] = r();
    m.joint_torque[i] = r();
  }
  m.imu_orientation = {0.5, -0.5, 0.5, 0.5};
  m.imu_angular_velocity = {r(), r(), r()};
  m.imu_linear_acceleration = {r(), r(), r()};
  m.foot_contact[0] = true;
  m.foot_normal_force[0] = 612.5;
  m.foot_normal_force[1] = 0.25;
  const pivot_msg_SensorState back = to_msg(from_msg(m), m.seq, m.stamp_ns);
  EXPECT_TRUE(same_bytes(m, back));
}

TEST(Convert, JointCommandRoundTripAndUnknownMode) {
  pivot_msg_JointCommand m{};
  m.seq = 9;
  m.sensor_seq = 99;
  m.stamp_ns = 1234567;
  m.mode = pivot_msg_MODE_DAMPING;
  for (int i = 0; i < 6; ++i) m.torque[i] = r();
  m.damping_gain = 4.5;
  set_string(m.sender, "mpc-standby");
  const JointCommandSample c = from_msg(m);
  EXPECT_EQ(c.mode, CommandMode::Damping);
  EXPECT_EQ(c.sender, "mpc-standby");
  pivot_msg_JointCommand back = to_msg(c);
  EXPECT_EQ(std::memcmp(&m, &back, offsetof(pivot_msg_JointCommand, sender)), 0);
  EXPECT_STREQ(back.sender, m.sender);
  EXPECT_FALSE(c.impact_torque) << "no anticipated impact answer unless flagged";
  EXPECT_FALSE(back.has_impact_torque);
  m.has_impact_torque = true;
  for (int i = 0; i < 6; ++i) m.impact_torque[i] = r();
  const JointCommandSample a = from_msg(m);
  ASSERT_TRUE(a.impact_torque);
  const pivot_msg_JointCommand back_a = to_msg(a);
  EXPECT_TRUE(back_a.has_impact_torque);
  EXPECT_EQ(std::memcmp(back_a.impact_torque, m.impact_torque, sizeof m.impact_torque), 0);
  m.has_impact_torque = false;
  m.mode = static_cast<pivot_msg_CommandMode>(7);
  const JointCommandSample u = from_msg(m);
  EXPECT_EQ(u.mode, CommandMode::Unknown);
  EXPECT_EQ(u.raw_mode, 7);
  const pivot_msg_JointCommand passed = to_msg(u);
  EXPECT_EQ(raw_enum(passed.mode), 7);  // passed on as received
  // A sender filling all 32 characters (no terminator within the field's bound).
  std::memset(m.sender, 'x', sizeof m.sender);
  EXPECT_EQ(from_msg(m).sender.size(), sizeof m.sender);
}

TEST(Convert, RobotStateRoundTripAndProblems) {
  pivot_msg_RobotState m{};
  m.sensor_seq = 5;
  m.stamp_ns = 5000000;
  m.stance = pivot_msg_LEG_LEFT;
  m.step_index = 17;
  for (int i = 0; i < kNumQ; ++i) {
    m.q[i] = r();
    m.qd[i] = r();
    m.q_std[i] = r();
    m.qd_std[i] = r();
  }
  m.com_stance = {r(), r(), r()};
  m.com_velocity_stance = {r(), r(), r()};
  m.angular_momentum = {r(), r(), r()};
  m.valid = true;
  const RobotStateSample s = from_msg(m);
  EXPECT_EQ(s.stance, Leg::Left);
  EXPECT_TRUE(same_bytes(m, to_msg(s)));
  EXPECT_FALSE(robot_state_problem(m));
  pivot_msg_RobotState bad = m;
  bad.qd[3] = std::nan("");
  EXPECT_TRUE(robot_state_problem(bad));
  bad = m;
  bad.stance = static_cast<pivot_msg_Leg>(5);
  EXPECT_EQ(*robot_state_problem(bad), "unknown stance leg");
  bad = m;
  bad.valid = false;
  EXPECT_TRUE(robot_state_problem(bad));
}

TEST(Convert, GaitReferenceRoundTripAndProblems) {
  pivot_msg_GaitReference m{};
  m.sensor_seq = 42;
  m.stamp_ns = 42000000;
  m.step_index = 3;
  m.stance = pivot_msg_LEG_RIGHT;
  m.time_to_impact = 0.31;
  m.xL_minus = r();
  m.yL_minus = r();
  m.Lx_minus = r();
  m.yc_star = r();
  m.xs_target = r();
  m.ys_target = r();
  m.zc_dot_target = r();
  m.xc_plus = r();
  m.xs_plus = r();
  m.ys_plus = r();
  m.zs_plus = r();
  m.zc_plus = r();
  for (auto& k : m.kx) k = r();
  for (auto& k : m.ky) k = r();
  for (auto& k : m.kz) k = r();
  for (auto& k : m.kc) k = r();
  m.params = {0.7, -0.18, 0.12, 0.7, 0.75, 0.26, 0.75, 0.05, 250};
  GaitParameters base;
  base.lateral_law = LateralLaw::Capture;
  const GaitReferenceSample s = from_msg(m, base);
  EXPECT_TRUE(s.plan.valid);
  EXPECT_EQ(s.params.lateral_law, LateralLaw::Capture);  // not on the wire: from the base
  EXPECT_TRUE(same_bytes(m, to_msg(s)));
  EXPECT_FALSE(gait_reference_problem(m));
  pivot_msg_GaitReference bad = m;
  bad.kc[2] = INFINITY;
  EXPECT_TRUE(gait_reference_problem(bad));
  bad = m;
  bad.time_to_impact = 7;
  EXPECT_TRUE(gait_reference_problem(bad));
  bad = m;
  bad.params.Ly_star = NAN;  // the parameters and the step start drive every later sample's plan too
  EXPECT_EQ(gait_reference_problem(bad).value_or(""), "non-finite gait parameters");
  bad = m;
  bad.xc_plus = -INFINITY;
  EXPECT_EQ(gait_reference_problem(bad).value_or(""), "non-finite step start or targets");
}

TEST(Convert, MpcDiagnosticsFromASolution) {
  MpcSolution s;
  s.status = MpcStatus::FirstStepQp;
  s.solve_time_us = 12.5;
  s.iterations = 17;
  s.horizon = 11;
  s.slack = -2e-7;
  s.active_bounds = 0b100101;
  s.cost = 3.25;
  s.mu0 << 1, 2, 3, 4, 5, 6;
  const pivot_msg_MpcDiagnostics d = to_msg(s, 99, 123);
  EXPECT_EQ(d.status, pivot_msg_SOLVE_FIRST_STEP_QP);
  EXPECT_EQ(d.sensor_seq, 99u);
  EXPECT_EQ(d.stamp_ns, 123);
  EXPECT_EQ(d.iterations, 17u);
  EXPECT_EQ(d.horizon, 11u);
  EXPECT_EQ(d.slack, 2e-7);
  EXPECT_EQ(d.active_bounds, 0b100101u);
  EXPECT_EQ(d.cost, 3.25);
  EXPECT_EQ(d.mu[5], 6);
  for (const auto st : {MpcStatus::ClosedForm, MpcStatus::IpoptOptimal, MpcStatus::IpoptAcceptable, MpcStatus::Fallback}) {
    s.status = st;
    EXPECT_EQ(std::string(mpc_status_name(st)).empty(), false);
    EXPECT_NE(to_msg(s, 0, 0).status, pivot_msg_SOLVE_FIRST_STEP_QP);
  }
}

TEST(Convert, GroundTruthCommandReceiptsStayInsideTheirArray) {
  GroundTruthSample g;
  for (std::uint64_t k = 0; k < GroundTruthSample::kMaxCommandReceipts + 3; ++k)
    g.command_receipts.push_back({k, 10 + static_cast<std::int64_t>(k)});
  pivot_msg_GroundTruth m = dds::to_msg(g);
  EXPECT_EQ(m.command_receipt_count, GroundTruthSample::kMaxCommandReceipts);
  EXPECT_EQ(m.command_receipts_dropped, 3u);  // the ones that did not fit: counted
  m.command_receipt_count = 255;              // a hostile count: never read past the array
  EXPECT_EQ(dds::from_msg(m).command_receipts.size(), GroundTruthSample::kMaxCommandReceipts);
  const std::vector<CommandReceipt> read = dds::command_receipts(m);  // what the monitor reads
  ASSERT_EQ(read.size(), GroundTruthSample::kMaxCommandReceipts);
  EXPECT_EQ(read.back().sensor_seq, GroundTruthSample::kMaxCommandReceipts - 1);
}

TEST(Convert, GroundTruthRoundTrip) {
  GroundTruthSample g;
  g.seq = 77;
  g.stamp_ns = 123456789;
  g.sim_time = 4.5;
  g.stance = Leg::Left;
  g.step_index = 9;
  for (int i = 0; i < kNumQ; ++i) {
    g.state.q(i) = 0.1 * i;
    g.state.qd(i) = -0.2 * i;
  }
  for (int l = 0; l < kNumLinks; ++l) {
    g.bodies[l].p = Eigen::Vector3d(l, 2.0 * l, 0.5 + l);
    g.bodies[l].R = Eigen::AngleAxisd(0.3 * l, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  }
  g.frame.stance = Leg::Left;
  g.frame.origin = Eigen::Vector3d(1.5, -0.1, 0);
  g.frame.heading = 0.2;
  g.com = Eigen::Vector3d(1, 2, 3);
  g.angular_momentum = Eigen::Vector3d(4, 5, 6);
  g.pivot_force = Eigen::Vector3d(7, 8, 600);
  g.applied_torque = JointVector::Constant(12.5);
  g.clamped_commands = 3;
  g.rejected_commands = 4;
  g.fallen = true;
  g.fall_reason = "torso too low";
  g.command_receipts = {{75, 1000}, {76, 2000}};
  g.command_receipts_dropped = 5;
  g.late_command_ticks = 6;
  g.backup_ticks = 11;
  g.command_source = "mpc-b";
  g.source_switches = 12;
  g.max_switch_jump = 1.5;
  g.max_lane_divergence = 0.25;
  g.damping_ticks = 13;
  g.estopped = true;
  const GroundTruthSample b = dds::from_msg(dds::to_msg(g));
  ASSERT_EQ(b.command_receipts.size(), 2u);
  EXPECT_EQ(b.command_receipts[1].sensor_seq, 76u);
  EXPECT_EQ(b.command_receipts[1].received_ns, 2000);
  EXPECT_EQ(b.command_receipts_dropped, 5u);
  EXPECT_EQ(b.late_command_ticks, 6u);
  EXPECT_EQ(b.backup_ticks, 11u);
  EXPECT_EQ(b.command_source, "mpc-b");
  EXPECT_EQ(b.source_switches, 12u);
  EXPECT_EQ(b.max_switch_jump, 1.5);
  EXPECT_EQ(b.max_lane_divergence, 0.25);
  EXPECT_EQ(b.damping_ticks, 13u);
  EXPECT_TRUE(b.estopped);
  EXPECT_EQ(b.seq, g.seq);
  EXPECT_EQ(b.stamp_ns, g.stamp_ns);
  EXPECT_EQ(b.stance, Leg::Left);
  EXPECT_EQ(b.frame.stance, Leg::Left);
  EXPECT_EQ(b.step_index, 9u);
  EXPECT_EQ(b.state.q, g.state.q);
  EXPECT_EQ(b.state.qd, g.state.qd);
  for (int l = 0; l < kNumLinks; ++l) {
    EXPECT_EQ(b.bodies[l].p, g.bodies[l].p);
    EXPECT_TRUE(b.bodies[l].R.isApprox(g.bodies[l].R, 1e-12));
  }
  EXPECT_EQ(b.frame.origin, g.frame.origin);
  EXPECT_EQ(b.frame.heading, g.frame.heading);
  EXPECT_EQ(b.com, g.com);
  EXPECT_EQ(b.angular_momentum, g.angular_momentum);
  EXPECT_EQ(b.pivot_force, g.pivot_force);
  EXPECT_EQ(b.applied_torque, g.applied_torque);
  EXPECT_EQ(b.clamped_commands, 3u);
  EXPECT_EQ(b.rejected_commands, 4u);
  EXPECT_TRUE(b.fallen);
  EXPECT_EQ(b.fall_reason, "torso too low");
}

TEST(Convert, SimControlRoundTripAndAValidClockModeOnEveryCommand) {
  SimControlSample push;
  push.seq = 5;
  push.command = SimCommand::Push;
  push.push_force = Eigen::Vector3d(0, 120, 0);
  push.push_duration = 0.1;
  push.push_body = 0;
  const pivot_msg_SimControl m = to_msg(push);
  // Cyclone refuses to write an out-of-range enumerator: a push must carry a valid clock mode.
  EXPECT_TRUE(raw_enum(m.clock_mode) == pivot_msg_CLOCK_REALTIME || raw_enum(m.clock_mode) == pivot_msg_CLOCK_LOCKSTEP);
  const SimControlSample b = from_msg(m);
  EXPECT_EQ(b.seq, 5u);
  EXPECT_EQ(b.command, SimCommand::Push);
  EXPECT_EQ(b.push_force, push.push_force);
  EXPECT_DOUBLE_EQ(b.push_duration, 0.1);

  SimControlSample clock;
  clock.command = SimCommand::SetClock;
  clock.lockstep = true;
  EXPECT_EQ(raw_enum(to_msg(clock).clock_mode), pivot_msg_CLOCK_LOCKSTEP);
  EXPECT_EQ(from_msg(to_msg(clock)).lockstep, std::optional<bool>(true));
  clock.lockstep.reset();  // a SetClock without a mode stays unknown, for the writer to refuse
  EXPECT_FALSE(from_msg(to_msg(clock)).lockstep.has_value());
}
