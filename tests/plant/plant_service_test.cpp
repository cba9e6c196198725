// The plant service over DDS, in a separate process: lockstep sequencing, commanded torques in
// GroundTruth, rejection of bad commands, damping on stale commands, bad configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <fstream>

#include "GroundTruth.h"
#include "JointCommand.h"
#include "SensorState.h"
#include "ServiceStatus.h"
#include "pivot/dds/authority.hpp"
#include "pivot/dds/dds.hpp"
#include "process.hpp"

using namespace pivot;
using namespace std::chrono_literals;

namespace {

std::string tmp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "pivot_tests";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

struct Bus {
  explicit Bus(int domain)
      : p(domain),
        t_sensor(p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream()),
        t_truth(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream()),
        t_command(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream()),
        t_status(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status()),
        sensor(p, t_sensor, dds::qos::stream_history(2000)),
        truth(p, t_truth, dds::qos::stream_history(2000)),
        status(p, t_status, dds::qos::status_reader()),
        command(p, t_command, dds::qos::command_stream_writer(dds::kPrimaryPartition, 0.02)) {}
  dds::Participant p;
  dds::Topic t_sensor, t_truth, t_command, t_status;
  dds::Reader<pivot_msg_SensorState> sensor;
  dds::Reader<pivot_msg_GroundTruth> truth;
  dds::Reader<pivot_msg_ServiceStatus> status;
  dds::Writer<pivot_msg_JointCommand> command;

  template <class T>
  std::optional<T> next(const dds::Reader<T>& r, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (auto s = r.take()) return s;
      r.wait(5ms);
    }
    return std::nullopt;
  }
  void answer(std::uint64_t seq, const double (&torque)[6], pivot_msg_CommandMode mode = pivot_msg_MODE_TORQUE) {
    pivot_msg_JointCommand c{};
    c.seq = seq;
    c.sensor_seq = seq;
    c.mode = mode;
    for (int i = 0; i < 6; ++i) c.torque[i] = torque[i];
    dds::set_string(c.sender, "plant_service_test");
    command.write(c);
  }
};

test::ChildProcess start_plant(int domain, const std::string& clock, const std::string& log) {
  return test::ChildProcess({PIVOT_PLANT_BIN, "--domain", std::to_string(domain), "--clock", clock, "--initial", "crouched"},
                            tmp_path(log));
}

}  // namespace

// The lockstep contract of a plant process on `domain`: every sample answered in order steps it
// with that torque; a NaN and a garbage torque are rejected, counted in GroundTruth and
// ServiceStatus, logged with these words, and the plant goes on.
void lockstep_sequence_torques_and_rejections(int kDomain, Bus& bus, test::ChildProcess& plant, const std::string& nan_words,
                                              const std::string& garbage_words) {
  const double torque[6] = {5, -4, 3, -2, 1, 0.5};
  std::uint64_t expected = 0;
  int answered = 0, rejected_sent = 0;
  const double nan_torque[6] = {std::nan(""), 0, 0, 0, 0, 0};
  const double huge_torque[6] = {0, 0, 1e4, 0, 0, 0};
  while (answered < 300) {
    auto s = bus.next(bus.sensor, 5000ms);
    ASSERT_TRUE(s) << "no SensorState from the plant; log:\n" << plant.log();
    ASSERT_EQ(bus.sensor.matched(), 1u) << "another SensorState writer is on domain " << kDomain;
    if (s->seq + 1 == expected) continue;  // a re-publication of the sample we already answered
    ASSERT_EQ(s->seq, expected) << "gap in SensorState sequence numbers";

    // GroundTruth of this sample reports the torque applied in the step that led to it.
    auto g = bus.next(bus.truth, 2000ms);
    while (g && g->seq < s->seq) g = bus.next(bus.truth, 2000ms);  // re-publications of answered samples
    ASSERT_TRUE(g);
    ASSERT_EQ(g->seq, s->seq);
    // stamp_ns is the plant's clock (docs/messages.md): its simulated time, however fast lockstep
    // runs (a time-based controller, alip_footstep, steps on it; the MuJoCo plant's was the wall clock).
    EXPECT_NEAR(s->stamp_ns * 1e-9, g->sim_time, 1e-6) << "seq " << s->seq;
    if (expected > 0 && answered != 101 && answered != 201) {  // after a good command
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(g->applied_torque[i], torque[i], 1e-12) << "seq " << s->seq;
    }
    if (answered == 100) {
      bus.answer(s->seq, nan_torque);
      ++rejected_sent;
    } else if (answered == 200) {
      bus.answer(s->seq, huge_torque);
      ++rejected_sent;
    } else
      bus.answer(s->seq, torque);
    ++expected;
    ++answered;
  }
  // Rejections are counted in GroundTruth and ServiceStatus, logged, and the plant kept going.
  auto g = bus.next(bus.truth, 2000ms);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->rejected_commands, static_cast<std::uint64_t>(rejected_sent));
  std::optional<pivot_msg_ServiceStatus> st;
  for (int i = 0; i < 200 && !(st && st->rejected == 2); ++i) {
    if (auto s = bus.next(bus.status, 50ms)) st = s;
    if (auto s = bus.sensor.take()) bus.answer(s->seq, torque);
  }
  ASSERT_TRUE(st);
  EXPECT_EQ(std::string(st->name), "plant");
  EXPECT_EQ(st->rejected, 2u);
  EXPECT_EQ(plant.stop(), 0);
  const std::string log = plant.log();
  EXPECT_NE(log.find(nan_words), std::string::npos) << log;
  EXPECT_NE(log.find(garbage_words), std::string::npos) << log;
}

TEST(PlantService, LockstepSequenceTorquesAndRejections) {
  constexpr int kDomain = 110;
  Bus bus(kDomain);
  test::ChildProcess plant = start_plant(kDomain, "lockstep", "plant_lockstep.log");
  lockstep_sequence_torques_and_rejections(kDomain, bus, plant, "non-finite torque[0]", "out of range");
}

// The same contract kept by the MuJoCo plant (services/mujoco_plant, written from docs/hardware.md).
TEST(PlantService, TheMujocoPlantKeepsTheSameLockstepContract) {
  constexpr int kDomain = 112;
  Bus bus(kDomain);
  test::ChildProcess plant(
      {PIVOT_MUJOCO_PLANT_BIN, "--domain", std::to_string(kDomain), "--clock", "lockstep", "--initial", "crouched", "--model", PIVOT_MJCF},
      tmp_path("mujoco_plant_lockstep.log"));
  lockstep_sequence_torques_and_rejections(kDomain, bus, plant, "torque 0 not finite", "torque 2 = 10000");
}

TEST(PlantService, RealtimeStaleCommandsLeadToDamping) {
  constexpr int kDomain = 111;
  Bus bus(kDomain);
  test::ChildProcess plant = start_plant(kDomain, "realtime", "plant_realtime.log");
  const double torque[6] = {7, 7, 7, 7, 7, 7};
  // Command for 60 ms (the crouched robot falls after ~0.18 s), answering the newest sample.
  auto first = bus.next(bus.sensor, 5000ms);
  ASSERT_TRUE(first) << plant.log();
  ASSERT_EQ(bus.sensor.matched(), 1u) << "another SensorState writer is on domain " << kDomain;
  auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 60ms)
    if (auto s = bus.next(bus.sensor, 10ms)) bus.answer(s->seq, torque);
  // Stop commanding: after command_timeout_s (20 ms) the plant applies damping, -k * joint
  // velocity of the previous sample. Both streams are read with full history.
  std::this_thread::sleep_for(30ms);
  while (bus.sensor.take()) {}
  while (bus.truth.take()) {}
  std::this_thread::sleep_for(40ms);
  std::map<std::uint64_t, pivot_msg_SensorState> sensors;
  while (auto s = bus.sensor.take()) sensors[s->seq] = *s;
  int checked = 0;
  while (auto g2 = bus.truth.take()) {
    const auto prev = sensors.find(g2->seq - 1);
    if (prev == sensors.end() || g2->fallen) continue;
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(g2->applied_torque[j], -10.0 * prev->second.joint_velocity[j], 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 10) << "could not pair consecutive SensorState/GroundTruth samples";
  // The sensor stream keeps its rate (printed, not asserted: the machine is shared).
  while (bus.sensor.take()) {}
  t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(300ms);
  std::uint64_t samples = 0, first_seq = 0, last_seq = 0;
  while (auto s = bus.sensor.take()) {
    if (samples++ == 0) first_seq = s->seq;
    last_seq = s->seq;
  }
  EXPECT_EQ(last_seq - first_seq + 1, samples) << "gaps in the realtime sensor stream";
  std::printf("[ measured ] realtime SensorState rate seen by a subscriber: %.0f Hz\n",
              samples / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_GT(samples, 0u);
  std::optional<pivot_msg_ServiceStatus> st;
  for (int i = 0; i < 40 && !(st && st->state == pivot_msg_STATE_DEGRADED); ++i)
    if (auto s = bus.next(bus.status, 50ms)) st = s;
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, pivot_msg_STATE_DEGRADED);
  EXPECT_GT(st->fallbacks, 0u);
  EXPECT_EQ(plant.stop(), 0);
  EXPECT_NE(plant.log().find("stale"), std::string::npos);
}

// Lane b's copy of the sensor stream (SensorState_b, the standby lane's estimator's input): every
// sample on SensorState is on SensorState_b too, field for field; in lockstep the tick writes it,
// in real time with a backup tick the plant's thread on the backup's core does
// (backup_tick.lane_b_sensors: backup_core, the default), and the plant says where it ran.
bool same_sample(const pivot_msg_SensorState& a, const pivot_msg_SensorState& b) {
  auto eq = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return a.seq == b.seq && a.stamp_ns == b.stamp_ns && eq(a.joint_position, b.joint_position) && eq(a.joint_velocity, b.joint_velocity) &&
         eq(a.joint_torque, b.joint_torque) && eq(a.imu_orientation, b.imu_orientation) &&
         eq(a.imu_angular_velocity, b.imu_angular_velocity) && eq(a.imu_linear_acceleration, b.imu_linear_acceleration) &&
         eq(a.foot_contact, b.foot_contact) && eq(a.foot_normal_force, b.foot_normal_force);
}

TEST(PlantService, LaneBsSensorStreamCarriesEverySampleOfLaneAs) {
  constexpr int kDomain = 113;
  for (const std::string clock : {"lockstep", "realtime"}) {
    SCOPED_TRACE(clock);
    Bus bus(kDomain);
    dds::Topic t_b(bus.p, &pivot_msg_SensorState_desc, "SensorState_b", dds::qos::stream());
    dds::Reader<pivot_msg_SensorState> lane_b(bus.p, t_b, dds::qos::stream_history(2000));
    // Real time with the backup tick on core 1 and the shipped placement (SCHED_FIFO where permitted).
    const std::vector<std::pair<std::string, std::string>> env =
        clock == "realtime" ? std::vector<std::pair<std::string, std::string>>{{"PIVOT_PLACEMENT", ""}, {"PIVOT_BACKUP_TICK", "1"}}
                            : std::vector<std::pair<std::string, std::string>>{};
    test::ChildProcess plant({PIVOT_PLANT_BIN, "--domain", std::to_string(kDomain), "--clock", clock, "--initial", "crouched"},
                             tmp_path("plant_lane_b_" + clock + ".log"), env);
    std::map<std::uint64_t, pivot_msg_SensorState> a, b;
    const double torque[6] = {0, 0, 0, 0, 0, 0};
    const auto t0 = std::chrono::steady_clock::now();
    while (a.size() < 300 && std::chrono::steady_clock::now() - t0 < 10s) {
      auto s = bus.next(bus.sensor, 100ms);
      if (!s) continue;
      if (a.emplace(s->seq, *s).second && clock == "lockstep") bus.answer(s->seq, torque);
      while (auto m = lane_b.take()) b.emplace(m->seq, *m);
    }
    ASSERT_GE(a.size(), 300u) << plant.log();
    std::this_thread::sleep_for(50ms);
    while (auto m = lane_b.take()) b.emplace(m->seq, *m);
    int missing = 0, different = 0;
    for (const auto& [seq, sample] : a) {
      if (seq < 5) continue;  // before the second reader had matched
      const auto it = b.find(seq);
      if (it == b.end())
        ++missing;
      else if (!same_sample(sample, it->second))
        ++different;
    }
    EXPECT_EQ(different, 0);
    EXPECT_EQ(plant.stop(), 0);
    const std::string log = plant.log();
    if (clock == "realtime") {
      EXPECT_NE(log.find("placement of lane b's sensor samples: pinned to cores 1"), std::string::npos) << log;
      // Every sample, in order; one lost only from a full queue (core 1 stalled 64 ms), counted,
      // never silently: what is missing is at most what the plant counted.
      const std::smatch m = [&] {
        std::smatch r;
        std::regex_search(log, r, std::regex(R"(lane b's sensor samples from core 1: (\d+) of (\d+) handed over \((\d+) dropped)"));
        return r;
      }();
      ASSERT_EQ(m.size(), 4u) << log;
      EXPECT_LE(missing, std::stoi(m[3])) << "samples of SensorState never on SensorState_b, of " << a.size();
      EXPECT_LT(missing, static_cast<int>(a.size()) / 10);
      std::printf("[ measured ] real time: %d of %zu samples not on SensorState_b; the plant: %s of %s handed over, %s dropped\n", missing,
                  a.size(), m.str(1).c_str(), m.str(2).c_str(), m.str(3).c_str());
    } else {
      EXPECT_EQ(missing, 0) << "samples of SensorState never on SensorState_b, of " << a.size();
      EXPECT_EQ(log.find("lane b's sensor samples from core"), std::string::npos) << "lockstep: the tick writes both\n" << log;
    }
  }
}

TEST(PlantService, BadConfigurationExitsWithAClearError) {
  const std::string bad = tmp_path("bad_plant.yaml");
  std::ofstream(bad) << "clock: realtime\ncommand_timeout_s: -1\n";
  test::ChildProcess p({PIVOT_PLANT_BIN, "--config", bad}, tmp_path("bad_plant.log"));
  EXPECT_EQ(p.wait(10000ms), 3);
  EXPECT_NE(p.log().find("command_timeout_s' must be > 0"), std::string::npos) << p.log();
  std::ofstream(bad) << "clock: [unclosed\n";
  test::ChildProcess p2({PIVOT_PLANT_BIN, "--config", bad}, tmp_path("bad_plant2.log"));
  EXPECT_EQ(p2.wait(10000ms), 3);
  EXPECT_NE(p2.log().find("YAML syntax error"), std::string::npos) << p2.log();
  std::ofstream(bad) << "clokc: realtime\n";
  test::ChildProcess p3({PIVOT_PLANT_BIN, "--config", bad}, tmp_path("bad_plant3.log"));
  EXPECT_EQ(p3.wait(10000ms), 3);
  EXPECT_NE(p3.log().find("'clokc' is not a known key"), std::string::npos) << p3.log();
}
