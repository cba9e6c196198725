// Faults and bad input, each bounded in time, each on its own DDS domain (170-173, 189-191, 216-218; fault_kill_test.sh has 174-188):
// NaN / Inf / out-of-range values in every message type a service consumes are rejected,
// counted in ServiceStatus.rejected and logged, and the service keeps running; a second
// second JointCommand writer is counted by the plant, and a standby's declared strength
// never outranks the primary.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "GaitReference.h"
#include "GroundTruth.h"
#include "MpcDiagnostics.h"
#include "JointCommand.h"
#include "RobotState.h"
#include "SensorState.h"
#include "ServiceStatus.h"
#include "SimControl.h"
#include "pivot/dds/authority.hpp"
#include "pivot/dds/dds.hpp"
#include "process.hpp"
#include "rogue_writer.hpp"

using namespace pivot;
using namespace std::chrono_literals;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string log_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "pivot_fault_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Latest ServiceStatus per service name.
struct StatusWatch {
  explicit StatusWatch(const dds::Participant& p)
      : topic(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status()),
        reader(p, topic, dds::qos::partitioned(dds::qos::stream_history(256), {"*"})) {}
  void poll() {
    while (auto s = reader.take()) latest[s->name] = *s;
  }
  // Waits until `pred` holds for service `name`.
  template <class Pred>
  bool wait_for(const std::string& name, Pred pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      poll();
      auto it = latest.find(name);
      if (it != latest.end() && pred(it->second)) return true;
      reader.wait(20ms);
    }
    return false;
  }
  dds::Topic topic;
  dds::Reader<pivot_msg_ServiceStatus> reader;
  std::map<std::string, pivot_msg_ServiceStatus> latest;
};

template <class T>
void wait_matched(const dds::Writer<T>& w) {
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (w.matched() == 0 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(10ms);
  ASSERT_GT(w.matched(), 0u);
  std::this_thread::sleep_for(200ms);
}

pivot_msg_SensorState good_sensor(std::uint64_t seq) {
  pivot_msg_SensorState s{};
  s.seq = seq;
  s.stamp_ns = static_cast<std::int64_t>(seq) * 1000000;
  s.imu_orientation = {1, 0, 0, 0};
  s.imu_linear_acceleration = {0, 0, 9.81};
  s.foot_contact[0] = true;
  s.foot_normal_force[0] = 600;
  s.joint_position[2] = 0.3;
  s.joint_position[5] = 0.3;
  return s;
}

std::uint64_t rejected(const StatusWatch& w, const std::string& name) {
  auto it = w.latest.find(name);
  return it == w.latest.end() ? 0 : it->second.rejected;
}

}  // namespace

TEST(Faults, EstimatorRejectsNonFiniteAndOutOfRangeSensorState) {
  constexpr int kDomain = 170;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  StatusWatch status(p);
  test::ChildProcess est({PIVOT_BIN_DIR "/pivot_estimator", "--domain", d}, log_path("est.log"));
  dds::Topic t(p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
  dds::Writer<pivot_msg_SensorState> w(p, t, dds::qos::stream());
  wait_matched(w);
  std::uint64_t seq = 1;
  w.write(good_sensor(seq++));
  std::this_thread::sleep_for(50ms);
  int bad = 0;
  for (int kind = 0; kind < 4; ++kind) {
    pivot_msg_SensorState s = good_sensor(seq++);
    if (kind == 0) s.joint_position[1] = kNaN;
    if (kind == 1) s.joint_velocity[4] = kInf;
    if (kind == 2) s.imu_angular_velocity.y = -kInf;
    if (kind == 3) s.imu_orientation = {3, 0, 0, 0};  // not a unit quaternion
    w.write(s);
    ++bad;
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(status.wait_for(
      "estimator", [&](const auto& s) { return s.rejected >= static_cast<std::uint64_t>(bad); }, 5s))
      << est.log();
  EXPECT_TRUE(est.running());
  std::printf("[ measured ] estimator: %llu of %d bad SensorState samples rejected; last error: %s\n",
              static_cast<unsigned long long>(rejected(status, "estimator")), bad, status.latest["estimator"].last_error);
  EXPECT_NE(est.log().find("rejected"), std::string::npos);
  EXPECT_EQ(est.stop(), 0);
}

TEST(Faults, PlannerAndMpcRejectBadRobotStateGaitReferenceAndParameters) {
  // The planner (domain 171) and the MPC (domain 189) on separate domains, so that the
  // planner's own GaitReference for a good state cannot race with the bad one sent here.
  constexpr int kPlannerDomain = 171, kMpcDomain = 189;
  dds::Participant pp(kPlannerDomain), pm(kMpcDomain);
  StatusWatch planner_status(pp), mpc_status(pm);
  test::ChildProcess planner({PIVOT_BIN_DIR "/pivot_planner", "--domain", std::to_string(kPlannerDomain)}, log_path("planner.log"));
  test::ChildProcess mpc({PIVOT_BIN_DIR "/pivot_mpc", "--domain", std::to_string(kMpcDomain)}, log_path("mpc.log"));
  dds::Topic tsp(pp, &pivot_msg_RobotState_desc, "RobotState", dds::qos::stream());
  dds::Topic tp(pp, &pivot_msg_GaitParameters_desc, "GaitParametersCommand", dds::qos::command());
  dds::Topic tsm(pm, &pivot_msg_RobotState_desc, "RobotState", dds::qos::stream());
  dds::Topic tr(pm, &pivot_msg_GaitReference_desc, "GaitReference", dds::qos::stream());
  dds::Topic tc(pm, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Writer<pivot_msg_RobotState> ws_planner(pp, tsp, dds::qos::stream());
  dds::Writer<pivot_msg_GaitParameters> wp(pp, tp, dds::qos::command());
  dds::Writer<pivot_msg_RobotState> ws_mpc(pm, tsm, dds::qos::stream());
  dds::Writer<pivot_msg_GaitReference> wr(pm, tr, dds::qos::stream());
  dds::Reader<pivot_msg_JointCommand> commands(pm, tc, dds::qos::command_stream_reader(64));
  wait_matched(ws_planner);
  wait_matched(wp);
  wait_matched(ws_mpc);
  wait_matched(wr);
  // RobotState with NaN, to both.
  pivot_msg_RobotState s{};
  s.sensor_seq = 10;
  s.valid = true;
  s.stance = pivot_msg_LEG_RIGHT;
  s.q[3] = kNaN;
  ws_planner.write(s);
  ws_mpc.write(s);
  // To the MPC: a GaitReference with an infinite coefficient for a finite state.
  pivot_msg_RobotState s2{};
  s2.sensor_seq = 11;
  s2.valid = true;
  s2.stance = pivot_msg_LEG_RIGHT;
  pivot_msg_GaitReference r{};
  r.sensor_seq = 11;
  r.stance = pivot_msg_LEG_RIGHT;
  r.time_to_impact = 0.3;
  r.kc[2] = kInf;
  wr.write(r);
  ws_mpc.write(s2);
  // To the planner: gait parameters with NaN and out of range (negative COM height).
  pivot_msg_GaitParameters g{};
  g.z0 = kNaN;
  wp.write(g);
  pivot_msg_GaitParameters g2{0.9, 0.1, 0.08, 0.7, 0.5, 0.0, 0.01, 0.06, 250};
  g2.z0 = -1;
  wp.write(g2);
  ASSERT_TRUE(planner_status.wait_for(
      "planner", [](const auto& st) { return st.rejected >= 3; }, 10s))
      << planner.log();
  ASSERT_TRUE(mpc_status.wait_for(
      "mpc", [](const auto& st) { return st.rejected >= 2; }, 10s))
      << mpc.log();
  // The MPC answered both bad inputs with safe damping commands, never torque.
  int damping = 0, torque = 0;
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (damping + torque < 2 && std::chrono::steady_clock::now() < end) {
    commands.wait(20ms);
    while (auto c = commands.take()) (c->mode == pivot_msg_MODE_DAMPING ? damping : torque)++;
  }
  EXPECT_EQ(damping, 2);
  EXPECT_EQ(torque, 0);
  EXPECT_TRUE(planner.running());
  EXPECT_TRUE(mpc.running());
  std::printf("[ measured ] planner rejected %llu (last: %s)\n             mpc rejected %llu, %d damping commands (last: %s)\n",
              static_cast<unsigned long long>(rejected(planner_status, "planner")), planner_status.latest["planner"].last_error,
              static_cast<unsigned long long>(rejected(mpc_status, "mpc")), damping, mpc_status.latest["mpc"].last_error);
  EXPECT_EQ(mpc.stop(), 0);
  EXPECT_EQ(planner.stop(), 0);
}

// Lockstep recovers a lost answer at any hop: the plant re-publishes an unanswered sample and
// every stage answers the repeat with its first answer, unchanged (pivot/stream/answer_cache.hpp).
TEST(Faults, ARepublishedSampleIsAnsweredAgainUnchanged) {
  constexpr int kDomain = 191;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  StatusWatch status(p);
  test::ChildProcess est({PIVOT_BIN_DIR "/pivot_estimator", "--domain", d}, log_path("repeat_est.log"));
  test::ChildProcess planner({PIVOT_BIN_DIR "/pivot_planner", "--domain", d}, log_path("repeat_planner.log"));
  test::ChildProcess mpc({PIVOT_BIN_DIR "/pivot_mpc", "--domain", d}, log_path("repeat_mpc.log"));
  for (const char* name : {"estimator", "planner", "mpc"})
    ASSERT_TRUE(status.wait_for(
        name, [](const auto&) { return true; }, 15s))
        << name;
  dds::Topic ts(p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
  dds::Topic tc(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Writer<pivot_msg_SensorState> w(p, ts, dds::qos::stream());
  dds::Reader<pivot_msg_JointCommand> commands(p, tc, dds::qos::command_stream_reader(64));
  wait_matched(w);
  auto next_command = [&] {
    const auto end = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < end) {
      if (auto c = commands.take()) return std::optional<pivot_msg_JointCommand>(*c);
      commands.wait(20ms);
    }
    return std::optional<pivot_msg_JointCommand>();
  };
  pivot_msg_SensorState s = good_sensor(1);
  w.write(s);
  const auto first = next_command();
  ASSERT_TRUE(first) << mpc.log();
  EXPECT_EQ(first->sensor_seq, 1u);
  s.joint_position[2] += 0.01;  // a re-published sample carries fresh sensor noise
  w.write(s);
  const auto again = next_command();
  ASSERT_TRUE(again) << est.log() << mpc.log();
  EXPECT_EQ(again->sensor_seq, 1u);
  EXPECT_EQ(again->seq, first->seq);  // the same command, not a new one
  EXPECT_EQ(again->mode, first->mode);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(again->torque[i], first->torque[i]) << i;
  EXPECT_EQ(mpc.stop(), 0);
  EXPECT_EQ(planner.stop(), 0);
  EXPECT_EQ(est.stop(), 0);
  EXPECT_NE(est.log().find("1 re-published samples answered again"), std::string::npos) << est.log();
  EXPECT_NE(mpc.log().find("1 re-published samples answered again"), std::string::npos) << mpc.log();
}

// DDS ownership strength is self-declared: a controller declaring 1000 would own an EXCLUSIVE
// topic. The plant reads JointCommand SHARED and ranks a writer by its partition: a standby
// declaring 1000 and answering every sample at once with 150 N m is never obeyed while the
// primary is live (without security any program may claim the primary partition too:
// docs/security.md says what that allows; Security.AStandbyIdentity... is the secured case).
TEST(Faults, AStandbyDeclaringStrength1000IsNeverObeyedWhileThePrimaryIsLive) {
  constexpr int kDomain = 218;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  StatusWatch status(p);
  dds::Topic tt(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, tt, dds::qos::stream_history(4096));
  test::ChildProcess est({PIVOT_BIN_DIR "/pivot_estimator", "--domain", d}, log_path("rogue_est.log"));
  test::ChildProcess planner({PIVOT_BIN_DIR "/pivot_planner", "--domain", d}, log_path("rogue_planner.log"));
  test::ChildProcess mpc({PIVOT_BIN_DIR "/pivot_mpc", "--domain", d}, log_path("rogue_mpc.log"));
  std::this_thread::sleep_for(500ms);
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "lockstep"}, log_path("rogue_plant.log"));
  std::atomic<bool> done{false};
  std::uint64_t ticks = 0, obeyed = 0;
  unsigned first_step = 0, last_step = 0;
  bool fallen = false;
  std::thread watch([&] {
    while (!done) {
      truth.wait(20ms);
      while (auto g = truth.take()) {
        if (!ticks++) first_step = g->step_index;
        last_step = g->step_index;
        obeyed += test::rogue_applied(g->applied_torque);
        fallen = fallen || g->fallen;
      }
    }
  });
  ASSERT_TRUE(status.wait_for(
      "plant", [](const auto& s) { return s.state == pivot_msg_STATE_RUNNING; }, 15s))
      << plant.log();
  const test::RogueResult r = test::run_rogue_writer(p, "RobotState", dds::kStandbyPartition, 1000, 6.0);
  done = true;
  watch.join();
  ASSERT_TRUE(status.wait_for(
      "plant", [&](const auto& s) { return s.input_writers == 1; }, 5s))
      << plant.log();
  const pivot_msg_ServiceStatus ps = status.latest["plant"];
  EXPECT_GT(r.written, 1000u);
  EXPECT_GE(r.matched_readers, 1u);  // it reached the plant
  EXPECT_EQ(obeyed, 0u);
  EXPECT_FALSE(fallen) << plant.log();
  EXPECT_GE(last_step, first_step + 5) << "the walk did not go on";
  EXPECT_EQ(ps.source_switches, 0u);
  std::printf(
      "[ measured ] standby-partition writer (strength 1000): %llu commands written; plant: %llu rejected, %llu of %llu ticks "
      "obeyed it, %llu owner switches, steps %u -> %u, fallen %d; log: \"%s\"\n",
      static_cast<unsigned long long>(r.written), static_cast<unsigned long long>(ps.rejected), static_cast<unsigned long long>(obeyed),
      static_cast<unsigned long long>(ticks), static_cast<unsigned long long>(ps.source_switches), first_step, last_step, fallen,
      ps.last_error);
  EXPECT_EQ(plant.stop(), 0);
  EXPECT_EQ(mpc.stop(), 0);
  EXPECT_EQ(planner.stop(), 0);
  EXPECT_EQ(est.stop(), 0);
}

TEST(Faults, PlantRejectsBadJointCommandAndSimControl) {
  constexpr int kDomain = 172;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  StatusWatch status(p);
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "realtime"}, log_path("plant.log"));
  dds::Topic tc(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Topic tk(p, &pivot_msg_SimControl_desc, "SimControl", dds::qos::command());
  dds::Writer<pivot_msg_JointCommand> wc(p, tc, dds::qos::command_stream_writer(dds::kPrimaryPartition, 0.02));
  dds::Writer<pivot_msg_SimControl> wk(p, tk, dds::qos::command());
  wait_matched(wc);
  wait_matched(wk);
  for (int kind = 0; kind < 3; ++kind) {
    pivot_msg_JointCommand c{};
    c.mode = pivot_msg_MODE_TORQUE;
    dds::set_string(c.sender, "fault_test");
    c.torque[kind] = kind == 0 ? kNaN : kind == 1 ? -kInf : 1e4;  // 1e4 N m: 40x the limit, garbage
    wc.write(c);
    std::this_thread::sleep_for(10ms);  // the plant keeps only the newest command (keep-last-1): one per tick
  }
  pivot_msg_SimControl k{};
  k.command = pivot_msg_SIM_PUSH;
  k.push_force = {kNaN, 0, 0};
  k.push_duration = 0.1;
  wk.write(k);
  pivot_msg_SimControl k2{};
  k2.command = pivot_msg_SIM_PUSH;
  k2.push_force = {10, 0, 0};
  k2.push_duration = 1e9;  // out of range
  wk.write(k2);
  ASSERT_TRUE(status.wait_for(
      "plant", [](const auto& st) { return st.rejected >= 5; }, 5s))
      << plant.log();
  EXPECT_TRUE(plant.running());
  std::printf("[ measured ] plant rejected %llu (last: %s)\n", static_cast<unsigned long long>(rejected(status, "plant")),
              status.latest["plant"].last_error);
  EXPECT_EQ(plant.stop(), 0);
}

TEST(Faults, CommandWritersOfEitherPartitionAreCountedNotAConflict) {
  constexpr int kDomain = 173;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  StatusWatch status(p);
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "realtime"}, log_path("plant2.log"));
  dds::Topic tc(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  auto first = std::make_unique<dds::Writer<pivot_msg_JointCommand>>(p, tc, dds::qos::command_stream_writer(dds::kPrimaryPartition, 0.02));
  wait_matched(*first);
  ASSERT_TRUE(status.wait_for(
      "plant", [](const auto& st) { return st.input_writers == 1; }, 5s));
  // Two controller lanes write JointCommand: which one drives is decided by their partitions and
  // answers (pivot::SourceArbitration), so a second writer, standby or primary, is counted and the
  // plant stays RUNNING; one in the default partition is no writer of the plant's at all.
  dds::Participant other(kDomain);
  dds::Topic tc2(other, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  {
    dds::Writer<pivot_msg_JointCommand> weaker(other, tc2, dds::qos::command_stream_writer(dds::kStandbyPartition, 0.02));
    ASSERT_TRUE(status.wait_for(
        "plant", [](const auto& st) { return st.input_writers == 2; }, 5s));
  }
  dds::Writer<pivot_msg_JointCommand> outside(other, tc2, dds::qos::stream());  // the default partition
  dds::Writer<pivot_msg_JointCommand> equal(other, tc2, dds::qos::command_stream_writer(dds::kPrimaryPartition, 0.02));
  ASSERT_TRUE(status.wait_for(
      "plant", [](const auto& st) { return st.input_writers == 2; }, 5s))
      << plant.log();
  EXPECT_EQ(outside.matched(), 0u);
  std::this_thread::sleep_for(300ms);
  status.poll();
  EXPECT_EQ(std::string(status.latest["plant"].last_error).find("same ownership"), std::string::npos);
  EXPECT_NE(plant.log().find("2 JointCommand writer(s)"), std::string::npos) << plant.log();
  std::printf("[ measured ] plant with two command writers in the primary partition: %u writers, last error '%s'\n",
              status.latest["plant"].input_writers, status.latest["plant"].last_error);
  EXPECT_EQ(plant.stop(), 0);
}

TEST(Faults, MalformedConfigsStopEveryServiceWithAClearError) {
  // A YAML syntax error, an unknown key and a wrong type, for each service: exit status 3 and
  // a message that names the file (and the key), before any DDS traffic.
  const auto dir = std::filesystem::temp_directory_path() / "pivot_fault_test";
  std::filesystem::create_directories(dir);
  struct Case {
    const char* name;
    const char* text;
    const char* expect;
  };
  const Case cases[] = {{"syntax.yaml", "service: {name: x\n  domain: [1,\n", "syntax.yaml"},
                        {"unknown.yaml", "service:\n  name: x\nno_such_key: 1\n", "no_such_key"},
                        {"type.yaml", "service:\n  name: x\n  status_period_s: fast\n", "status_period_s"}};
  const char* services[] = {"pivot_plant", "pivot_estimator", "pivot_planner", "pivot_mpc"};
  int checked = 0;
  for (const char* svc : services) {
    for (const Case& c : cases) {
      const std::string path = (dir / (std::string(svc) + "_" + c.name)).string();
      std::ofstream(path) << c.text;
      test::ChildProcess p({std::string(PIVOT_BIN_DIR) + "/" + svc, "--config", path, "--domain", "216"},
                           log_path(std::string(svc) + "_" + c.name + ".log"));
      const int rc = p.wait(10s);
      EXPECT_EQ(rc, 3) << svc << " with " << c.name << ":\n" << p.log();
      EXPECT_NE(p.log().find(c.expect), std::string::npos) << svc << " with " << c.name << ":\n" << p.log();
      ++checked;
    }
  }
  std::printf("[ measured ] %d malformed configs: every service exited with status 3 naming the file/key\n", checked);
}

TEST(Faults, MonitorLeavesOutNonFiniteSamples) {
  // The monitor (pivot walk's statistics) consumes GroundTruth, MpcDiagnostics and
  // GaitReference: non-finite samples are counted and left out, the summary stays valid JSON.
  constexpr int kDomain = 217;
  const auto out = std::filesystem::temp_directory_path() / "pivot_fault_test" / "monitor";
  std::filesystem::remove_all(out);
  dds::Participant p(kDomain);
  dds::Topic tg(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Topic td(p, &pivot_msg_MpcDiagnostics_desc, "MpcDiagnostics", dds::qos::stream());
  dds::Writer<pivot_msg_GroundTruth> wg(p, tg, dds::qos::stream());
  dds::Writer<pivot_msg_MpcDiagnostics> wd(p, td, dds::qos::stream());
  test::ChildProcess mon(
      {PIVOT_BIN_DIR "/pivot_monitor", "--domain", std::to_string(kDomain), "--seconds", "0.1", "--timeout", "20", "--out", out.string()},
      log_path("monitor.log"));
  wait_matched(wg);
  wait_matched(wd);
  int bad = 0;
  for (int i = 1; i <= 120; ++i) {
    pivot_msg_GroundTruth g{};
    g.seq = static_cast<std::uint64_t>(i);
    g.sim_time = i * 1e-3;
    g.stance = pivot_msg_LEG_RIGHT;
    g.com_stance = {0, 0.1, 0.9};
    g.pivot_force = {0, 0, 600};
    // Bad samples only before t = 0.1 s, where the monitor stops (--seconds 0.1).
    const bool bad_truth = i <= 100 && (i % 20 == 0 || i % 25 == 0);
    if (bad_truth && i % 20 == 0) g.q[2] = kNaN;
    if (bad_truth && i % 25 == 0) g.pivot_force.z = kInf;
    bad += bad_truth;
    wg.write(g);
    if (i % 10 == 0 && i <= 100) {
      pivot_msg_MpcDiagnostics d{};
      d.sensor_seq = g.seq;
      d.solve_time_us = i % 30 == 0 ? kNaN : 10.0;
      bad += i % 30 == 0;
      wd.write(d);
    }
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(mon.wait(20s), 0) << mon.log();
  std::ifstream f(out / "summary.json");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string summary = ss.str();
  EXPECT_NE(summary.find("\"rejected_samples\": " + std::to_string(bad)), std::string::npos) << summary << mon.log();
  EXPECT_EQ(summary.find("nan"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("inf"), std::string::npos) << summary;
  std::printf("[ measured ] monitor: %d non-finite samples (GroundTruth, MpcDiagnostics) counted and left out\n", bad);
}

// Sensor samples the plant publishes in `window` (its tick rate, holding or stepping).
double sensor_rate(dds::Reader<pivot_msg_SensorState>& r, std::chrono::milliseconds window) {
  while (r.take()) {}
  std::uint64_t first = 0, last = 0;
  bool any = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < window) {
    r.wait(5ms);
    while (auto s = r.take()) {
      if (!any) first = s->seq;
      last = s->seq;
      any = true;
    }
  }
  return any ? (last - first) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() : 0;
}

// A flood of SimControl and GaitParametersCommand samples (at least 100,000 of each, for 3 s,
// as fast as one thread writes them: ~75,000/s of each here), from writers that never block (reliable, keep-last-1: what an attacker or a runaway script
// would use): the plant keeps its tick rate, the command queues stay bounded (reader
// resource limits, at most 8 SimControl per tick) and every refused sample is counted.
TEST(Faults, FloodOfCommandsLeavesTheTickRateAndIsCounted) {
  constexpr int kDomain = 190;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  StatusWatch status(p);
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "realtime"}, log_path("plant_flood.log"));
  test::ChildProcess planner({PIVOT_BIN_DIR "/pivot_planner", "--domain", d}, log_path("planner_flood.log"));
  dds::Topic ts(p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
  dds::Reader<pivot_msg_SensorState> sensors(p, ts, dds::qos::stream_history(4096));
  dds::Topic tk(p, &pivot_msg_SimControl_desc, "SimControl", dds::qos::command());
  dds::Topic tp(p, &pivot_msg_GaitParameters_desc, "GaitParametersCommand", dds::qos::command());
  dds::Writer<pivot_msg_SimControl> wk(p, tk, dds::qos::stream());
  dds::Writer<pivot_msg_GaitParameters> wp(p, tp, dds::qos::stream());
  wait_matched(wk);
  wait_matched(wp);
  ASSERT_TRUE(status.wait_for(
      "plant", [](const auto&) { return true; }, 5s))
      << plant.log();
  ASSERT_TRUE(status.wait_for(
      "planner", [](const auto&) { return true; }, 5s))
      << planner.log();
  // The reference: the median of three 1 s windows (a shared machine has hiccups of its own).
  std::vector<double> ref;
  for (int i = 0; i < 3; ++i) ref.push_back(sensor_rate(sensors, 1000ms));
  std::sort(ref.begin(), ref.end());
  const double before = ref[1];
  // The flood goes on while the rate is measured: three 1 s windows (median), at least
  // 100,000 samples of each topic, as fast as one thread can write them.
  constexpr long kFlood = 100000;
  std::atomic<bool> stop{false};
  std::atomic<long> written{0};
  const auto t0 = std::chrono::steady_clock::now();
  // One thread at the lowest CPU priority: the flooder stands for a sender on another host
  // and must not take the plant's core on a 2-core machine (what is measured is what the
  // plant does with the samples, not how the test harness competes for CPU).
  std::thread flood([&] {
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
    pivot_msg_GaitParameters g{};  // all zero: z0 = 0 is invalid, refused by the planner
    pivot_msg_SimControl k{};
    k.command = pivot_msg_SIM_PUSH;  // with a non-finite force: refused by the plant
    k.push_force = {kNaN, 0, 0};
    k.push_duration = 0.1;
    for (long i = 0; !stop || i < kFlood; ++i) {
      k.seq = static_cast<std::uint64_t>(i);
      wk.write(k);
      wp.write(g);
      written = i + 1;
    }
  });
  std::vector<double> dur;
  for (int i = 0; i < 3; ++i) dur.push_back(sensor_rate(sensors, 1000ms));
  std::sort(dur.begin(), dur.end());
  const double during = dur[1];
  stop = true;
  flood.join();
  const double flood_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(1s);  // what was queued is drained and counted
  status.poll();
  ASSERT_TRUE(status.wait_for(
      "plant", [](const auto& st) { return st.rejected > 0; }, 3s))
      << plant.log();
  ASSERT_TRUE(status.wait_for(
      "planner", [](const auto& st) { return st.rejected > 0; }, 3s))
      << planner.log();
  const auto& ps = status.latest["plant"];
  const auto& qs = status.latest["planner"];
  std::printf(
      "[ measured ] %ld SimControl + %ld GaitParametersCommand written in %.2f s; plant SensorState rate %.1f Hz before, "
      "%.1f Hz during (%.1f %%); plant refused %llu (read %llu), planner refused %llu (read %llu)\n",
      written.load(), written.load(), flood_s, before, during, 100 * (during - before) / before,
      static_cast<unsigned long long>(ps.rejected), static_cast<unsigned long long>(ps.messages_in),
      static_cast<unsigned long long>(qs.rejected), static_cast<unsigned long long>(qs.messages_in));
  EXPECT_GT(during, 0.95 * before) << "the flood slowed the plant's loop";
  // Nothing is taken without being counted: every SimControl read was refused (bad push).
  EXPECT_GE(ps.rejected, ps.messages_in) << "a flood sample was taken and not counted";
  EXPECT_TRUE(plant.running());
  EXPECT_TRUE(planner.running());
  EXPECT_EQ(plant.stop(), 0);
  const auto t_stop = std::chrono::steady_clock::now();
  EXPECT_EQ(planner.stop(), 0);
  std::printf("[ measured ] planner exit took %.2f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stop).count());
  EXPECT_NE(plant.log().find("rejected SimControl: push with a non-finite force"), std::string::npos) << plant.log();
}
