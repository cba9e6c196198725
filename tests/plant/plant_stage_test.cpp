// The plant stage without DDS, case by case (common/plant/include/pivot/plant/plant_stage.hpp),
// its real-time schedule (tick_pacer.hpp, backed_up_tick_schedule.hpp) and the SimControl
// handler (sim_control.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "pivot/plant/backed_up_tick_schedule.hpp"
#include "pivot/plant/plant_stage.hpp"
#include "pivot/plant/tick_pacer.hpp"
#include "test_support.hpp"

using namespace pivot;

namespace {

const InitialStates& states() {
  static const InitialStates s = load_initial_states(resolve_config("initial_states.yaml"), test::robot());
  return s;
}

struct Stage {
  explicit Stage(bool lockstep = false) {
    PlantServiceConfig c;
    c.lockstep = lockstep;
    stage = std::make_unique<PlantStage>(c, test::robot(), states(), [this](const std::string& e) { errors.push_back(e); });
  }
  std::unique_ptr<PlantStage> stage;
  std::vector<std::string> errors;
};

JointCommandSample command(std::uint64_t sensor_seq, CommandMode mode = CommandMode::Torque, double value = 5) {
  JointCommandSample c;
  c.sensor_seq = sensor_seq;
  c.mode = mode;
  c.torque = JointVector::Constant(value);
  c.sender = "test";
  c.writer_rank = 2;  // the primary partition's
  return c;
}

SimControlSample sim(SimCommand c) {
  SimControlSample s;
  s.command = c;
  s.raw_command = static_cast<int>(c);
  return s;
}

}  // namespace

TEST(PlantStage, HoldsTheInitialStateUntilTheFirstCommand) {
  Stage s;
  const CanonicalState before = s.stage->sample().truth.state;
  for (int i = 0; i < 5; ++i) s.stage->tick(0.001 * i);
  EXPECT_EQ(s.stage->seq(), 5u);             // a new sample every tick
  EXPECT_EQ(s.stage->counters().steps, 0u);  // but no physics step
  EXPECT_EQ(s.stage->plant().time(), 0.0);
  EXPECT_EQ(s.stage->sample().truth.state.q, before.q);
  EXPECT_TRUE(s.errors.empty());
}

TEST(PlantStage, StepsWithTheCommandedTorque) {
  Stage s;
  s.stage->offer(command(0), 0.0);
  s.stage->tick(0.0005);
  EXPECT_EQ(s.stage->counters().steps, 1u);
  EXPECT_EQ(s.stage->seq(), 1u);
  EXPECT_NEAR(s.stage->plant().time(), 0.001, 1e-12);
  const PlantSample out = s.stage->sample();
  EXPECT_EQ(out.truth.seq, 1u);
  EXPECT_TRUE(out.truth.applied_torque.isApprox(JointVector::Constant(5)));
}

TEST(PlantStage, DampsWhenCommandsGoStale) {
  Stage s;
  s.stage->offer(command(0), 0.0);
  for (int i = 1; i <= 21; ++i) s.stage->tick(0.001 * i);  // the answer to sample 0 ages with the samples published
  EXPECT_EQ(s.stage->counters().fallbacks, 0u);            // 20 samples: at the limit
  s.stage->tick(0.022);                                    // 21 samples after it (timeout 20 ms)
  EXPECT_EQ(s.stage->counters().fallbacks, 1u);
  EXPECT_TRUE(s.stage->degraded());
  EXPECT_FALSE(s.stage->sample().truth.applied_torque.isApprox(JointVector::Constant(5)));
  s.stage->offer(command(s.stage->seq()), 0.023);
  s.stage->tick(0.023);
  EXPECT_FALSE(s.stage->degraded());
}

TEST(PlantStage, CountsTicksSteppedBeforeTheAnswerToThePreviousSampleArrived) {
  Stage s;
  s.stage->offer(command(0), 0.0);
  s.stage->tick(0.001);  // answer to sample 0 there: in time
  EXPECT_EQ(s.stage->counters().late_commands, 0u);
  s.stage->tick(0.002);  // sample 1 published, no answer yet: stepped with the answer to 0
  EXPECT_EQ(s.stage->counters().late_commands, 1u);
  s.stage->offer(command(1), 0.0025);  // the late answer to 1 arrives; sample 2 is due next
  s.stage->tick(0.003);
  EXPECT_EQ(s.stage->counters().late_commands, 2u);
  s.stage->offer(command(3), 0.0035);
  s.stage->tick(0.004);
  EXPECT_EQ(s.stage->counters().late_commands, 2u);
  EXPECT_EQ(s.stage->sample().truth.late_command_ticks, 2u);
}

TEST(PlantStage, HandsOutTheFirstReceiptOfEachAnsweredSampleOnce) {
  Stage s;
  JointCommandSample c = command(0);
  c.received_ns = 1000;
  s.stage->offer(c, 0.0);
  c.received_ns = 1500;  // a second answer to sample 0: not a receipt
  s.stage->offer(c, 0.0);
  JointCommandSample unstamped = command(0);
  s.stage->offer(unstamped, 0.0);
  JointCommandSample bad = command(0);
  bad.received_ns = 1700;
  bad.torque(0) = std::numeric_limits<double>::infinity();  // refused: no receipt
  s.stage->offer(bad, 0.0);
  s.stage->tick(0.001);
  PlantSample out = s.stage->sample();
  ASSERT_EQ(out.truth.command_receipts.size(), 1u);
  EXPECT_EQ(out.truth.command_receipts[0].sensor_seq, 0u);
  EXPECT_EQ(out.truth.command_receipts[0].received_ns, 1000);
  EXPECT_TRUE(s.stage->sample().truth.command_receipts.empty());  // handed out once
  // More answers between two samples than a sample carries: the rest is counted as dropped.
  for (std::uint64_t k = 1; k <= GroundTruthSample::kMaxCommandReceipts + 2; ++k) {
    s.stage->tick(0.001 + 0.001 * k);
    JointCommandSample a = command(s.stage->seq());
    a.received_ns = 2000 + static_cast<std::int64_t>(k);
    s.stage->offer(a, 0.001 + 0.001 * k);
  }
  out = s.stage->sample();
  EXPECT_EQ(out.truth.command_receipts.size(), GroundTruthSample::kMaxCommandReceipts);
  EXPECT_EQ(out.truth.command_receipts_dropped, 2u);
  EXPECT_EQ(out.truth.command_receipts.front().received_ns, 2001);
}

TEST(PlantStage, CountsAndReportsEveryRefusedCommand) {
  Stage s;
  JointCommandSample bad = command(0);
  bad.torque(1) = std::numeric_limits<double>::quiet_NaN();
  s.stage->offer(bad, 0.0);
  s.stage->offer(command(7), 0.0);  // answers a sample not yet published
  EXPECT_EQ(s.stage->counters().rejected, 2u);
  ASSERT_EQ(s.errors.size(), 2u);
  EXPECT_NE(s.errors[0].find("rejected JointCommand from 'test'"), std::string::npos);
  s.stage->tick(0.001);
  EXPECT_EQ(s.stage->counters().steps, 0u);  // refused commands do not drive the joints
}

TEST(PlantStage, LockstepStepsOncePerAnswerAndSkipsOldAnswers) {
  Stage s(true);
  EXPECT_TRUE(s.stage->lockstep());
  EXPECT_FALSE(s.stage->answer(command(3), 0.0));  // a future sample: refused
  EXPECT_EQ(s.stage->counters().rejected, 1u);
  EXPECT_TRUE(s.stage->answer(command(0), 0.0));
  EXPECT_EQ(s.stage->seq(), 1u);
  EXPECT_FALSE(s.stage->answer(command(0), 0.0));  // a second answer to sample 0 (re-published): skipped
  EXPECT_EQ(s.stage->counters().rejected, 1u);
  EXPECT_EQ(s.stage->counters().steps, 1u);
  JointCommandSample bad = command(1);
  bad.mode = CommandMode::Unknown;
  EXPECT_TRUE(s.stage->answer(bad, 0.0));  // an invalid answer steps with damping
  EXPECT_EQ(s.stage->counters().steps, 2u);
  EXPECT_EQ(s.stage->counters().rejected, 2u);
  EXPECT_FALSE(s.stage->unanswered(0.0));
  EXPECT_EQ(s.stage->counters().unanswered, 1u);
  // Answers stamped with their reception time are receipts in lockstep too.
  JointCommandSample a = command(2);
  a.received_ns = 42;
  EXPECT_TRUE(s.stage->answer(a, 0.0));
  const PlantSample out = s.stage->sample();
  ASSERT_EQ(out.truth.command_receipts.size(), 1u);
  EXPECT_EQ(out.truth.command_receipts[0].sensor_seq, 2u);
  EXPECT_EQ(out.truth.command_receipts[0].received_ns, 42);
}

TEST(PlantStage, RefusesASimControlFloodBeyondTheCycleLimit) {
  Stage s;
  s.stage->begin_cycle();
  for (int i = 0; i < 8; ++i) EXPECT_FALSE(s.stage->control(sim(i % 2 ? SimCommand::Resume : SimCommand::Pause), 0.0));
  EXPECT_FALSE(s.stage->paused());
  s.stage->control(sim(SimCommand::Pause), 0.0);  // the ninth in one cycle
  EXPECT_FALSE(s.stage->paused());
  EXPECT_EQ(s.stage->counters().flooded, 1u);
  EXPECT_EQ(s.stage->counters().rejected, 1u);
  s.stage->begin_cycle();
  s.stage->control(sim(SimCommand::Pause), 0.0);
  EXPECT_TRUE(s.stage->paused());
}

TEST(PlantStage, AResetForgetsTheCommandsAndStartsAStance) {
  Stage s;
  s.stage->offer(command(0), 0.0);
  for (int i = 0; i < 10; ++i) s.stage->tick(0.001 * i);
  ASSERT_EQ(s.stage->counters().steps, 10u);
  EXPECT_TRUE(s.stage->control(sim(SimCommand::Reset), 0.01));  // publish the new state
  EXPECT_EQ(s.stage->seq(), 11u);
  EXPECT_EQ(s.stage->plant().time(), 0.0);
  s.stage->tick(0.011);
  EXPECT_EQ(s.stage->counters().steps, 10u);  // holds: the command before the reset is forgotten
  s.stage->offer(command(9), 0.011);          // computed before the reset: damping only
  s.stage->tick(0.012);
  EXPECT_EQ(s.stage->counters().steps, 11u);
  EXPECT_TRUE(s.stage->degraded());
  s.stage->offer(command(12), 0.012);
  s.stage->tick(0.013);
  EXPECT_FALSE(s.stage->degraded());
}

TEST(PlantStage, ReportsAFallOnceUntilAReset) {
  Stage s;
  for (int i = 0; i < 3000 && !s.stage->plant().fallen(); ++i) {
    s.stage->offer(command(s.stage->seq(), CommandMode::Zero), 0.001 * i);
    s.stage->tick(0.001 * i);
  }
  ASSERT_TRUE(s.stage->plant().fallen());  // limp joints
  for (int i = 0; i < 20; ++i) {
    s.stage->offer(command(s.stage->seq(), CommandMode::Zero), 3.0);
    s.stage->tick(3.0);
  }
  const auto falls = std::count_if(s.errors.begin(), s.errors.end(), [](const std::string& e) { return e.rfind("fallen:", 0) == 0; });
  EXPECT_EQ(falls, 1);
  EXPECT_TRUE(s.stage->degraded());
  ASSERT_TRUE(s.stage->control(sim(SimCommand::Reset), 3.0));
  EXPECT_FALSE(s.stage->plant().fallen());
}

TEST(PlantStage, AnUnknownInitialStateIsAnError) {
  PlantServiceConfig c;
  c.initial_state = "no-such-state";
  EXPECT_THROW(PlantStage(c, test::robot(), states(), nullptr), ConfigError)
      << "a configuration error: the service exits 3 naming the file";
}

TEST(TickPacer, TicksEveryPeriodWithoutDrift) {
  using namespace std::chrono;
  TickPacer p(1000);
  const TickPacer::TimePoint t0{seconds(100)};
  p.restart(t0);
  TickPacer::TimePoint due{};
  for (int i = 1; i <= 1000; ++i) due = p.next(t0 + microseconds(1000 * i - 300));  // woke 300 us early each time
  EXPECT_EQ(due, t0 + seconds(1));
  EXPECT_EQ(p.misses(), 0u);
}

TEST(TickPacer, AWakeMoreThanOneTickLateIsAMissAndRestarts) {
  using namespace std::chrono;
  TickPacer p(1000);
  const TickPacer::TimePoint t0{seconds(100)};
  p.restart(t0);
  EXPECT_EQ(p.next(t0 + microseconds(1900)), t0 + milliseconds(1));  // 0.9 tick late: still on schedule
  EXPECT_EQ(p.misses(), 0u);
  const auto late = t0 + milliseconds(7);
  EXPECT_EQ(p.next(late), late);  // 5 ticks late: one miss, no catch-up burst
  EXPECT_EQ(p.misses(), 1u);
  EXPECT_EQ(p.next(late), late + milliseconds(1));
  p.restart(t0 + seconds(5));  // after a pause
  EXPECT_EQ(p.next(t0 + seconds(5)), t0 + seconds(5) + milliseconds(1));
  EXPECT_EQ(p.misses(), 1u);
}

TEST(BackedUpTickSchedule, ThePrimaryServesOnTimeAndTheBackupFindsTheTickDone) {
  using namespace std::chrono;
  BackedUpTickSchedule s(1000, microseconds(300));
  const BackedUpTickSchedule::TimePoint t0{seconds(100)};
  s.restart(t0 + milliseconds(1));
  for (int i = 0; i < 1000; ++i) {
    const auto p = s.wake(TickServer::Primary), b = s.wake(TickServer::Backup);
    ASSERT_EQ(p.tick, static_cast<std::uint64_t>(i));
    ASSERT_EQ(b.tick, p.tick);  // the same tick, the backup a grace later
    ASSERT_EQ(p.at, t0 + milliseconds(1 + i));
    ASSERT_EQ(b.at, p.at + microseconds(300));
    ASSERT_TRUE(s.claim(p.tick, TickServer::Primary));
    EXPECT_FALSE(s.claim(p.tick, TickServer::Primary));  // once per tick
    EXPECT_FALSE(s.claim(b.tick, TickServer::Backup));
    s.done(p.at + microseconds(120));
    EXPECT_FALSE(s.claim(b.tick, TickServer::Backup));  // woke for a tick already done
  }
  EXPECT_EQ(s.ticks_by_primary(), 1000u);
  EXPECT_EQ(s.ticks_by_backup(), 0u);
  EXPECT_EQ(s.misses(), 0u);
}

TEST(BackedUpTickSchedule, TheBackupServesATickThePrimaryHasNotStartedWithoutAMiss) {
  using namespace std::chrono;
  BackedUpTickSchedule s(1000, microseconds(300));
  const BackedUpTickSchedule::TimePoint t0{seconds(100)};
  s.restart(t0);
  // The primary's core is descheduled for 5 ms: the backup takes each tick a grace late.
  for (int i = 0; i < 5; ++i) {
    const auto b = s.wake(TickServer::Backup);
    ASSERT_TRUE(s.claim(b.tick, TickServer::Backup));
    s.done(b.at + microseconds(100));
  }
  EXPECT_FALSE(s.claim(0, TickServer::Primary));  // the primary wakes for tick 0: long done
  const auto p = s.wake(TickServer::Primary);
  EXPECT_EQ(p.tick, 5u);
  EXPECT_EQ(p.at, t0 + milliseconds(5));
  EXPECT_EQ(s.ticks_by_backup(), 5u);
  EXPECT_EQ(s.misses(), 0u);
}

TEST(BackedUpTickSchedule, BothServersLateIsOneMissAndTheScheduleRestarts) {
  using namespace std::chrono;
  BackedUpTickSchedule s(1000, microseconds(300));
  const BackedUpTickSchedule::TimePoint t0{seconds(100)};
  s.restart(t0);
  ASSERT_TRUE(s.claim(0, TickServer::Primary));
  const auto late = t0 + milliseconds(4);  // both cores were held for 4 ms
  s.done(late);
  EXPECT_EQ(s.misses(), 1u);
  EXPECT_EQ(s.wake(TickServer::Primary).at, late);  // no burst of catch-up ticks
  ASSERT_TRUE(s.claim(1, TickServer::Primary));
  s.done(late + microseconds(100));
  EXPECT_EQ(s.wake(TickServer::Primary).at, late + milliseconds(1));
  s.restart(t0 + seconds(5));  // after a pause: no miss, the tick numbers go on
  EXPECT_EQ(s.wake(TickServer::Backup).tick, 2u);
  EXPECT_EQ(s.wake(TickServer::Primary).at, t0 + seconds(5));
  EXPECT_EQ(s.misses(), 1u);
}

TEST(BackedUpTickSchedule, ARestartInsideAClaimedTickEndsItAndTheNextCanBeClaimed) {
  using namespace std::chrono;
  BackedUpTickSchedule s(1000, microseconds(900));
  const BackedUpTickSchedule::TimePoint t0{seconds(100)};
  s.restart(t0);
  ASSERT_TRUE(s.claim(0, TickServer::Primary));
  s.restart(t0 + milliseconds(5));  // the tick found the plant paused: look again in 5 ms
  const auto w = s.wake(TickServer::Backup);
  EXPECT_EQ(w.tick, 1u);
  EXPECT_EQ(w.at, t0 + milliseconds(5) + microseconds(900));
  EXPECT_FALSE(s.claim(0, TickServer::Primary));
  EXPECT_TRUE(s.claim(1, TickServer::Backup));  // not stuck behind the ended claim
  s.done(w.at + microseconds(50));
  EXPECT_EQ(s.misses(), 0u);
}

TEST(BackedUpTickSchedule, TheConfigKeyItsOverridesAndItsLimits) {
  const std::string path = testing::TempDir() + "plant_backup_tick.yaml";
  auto load = [&](const std::string& extra) {
    std::ofstream(path) << "robot: " << resolve_config("robot.yaml") << "\n" << extra;
    return load_plant_service_config(path);
  };
  const char* placement = std::getenv("PIVOT_PLACEMENT");  // the test environment sets it
  const std::string saved = placement ? placement : "";
  unsetenv("PIVOT_PLACEMENT");
  unsetenv("PIVOT_BACKUP_TICK");
  EXPECT_EQ(load("").backup_tick.cpu, -1);  // no key: no backup
  const PlantServiceConfig c = load("backup_tick: {cpu: 1, grace_s: 0.0009}\n");
  EXPECT_EQ(c.backup_tick.cpu, 1);
  EXPECT_DOUBLE_EQ(c.backup_tick.grace_s, 0.0009);
  EXPECT_THROW(load("backup_tick: {cpu: 1, grace_s: 0.001}\n"), ConfigError);  // a whole period: the next tick's
  EXPECT_THROW(load("backup_tick: {cpu: -2}\n"), ConfigError);
  EXPECT_THROW(load("backup_tick: {core: 1}\n"), ConfigError);
  setenv("PIVOT_BACKUP_TICK", "off", 1);
  EXPECT_EQ(load("backup_tick: {cpu: 1}\n").backup_tick.cpu, -1);
  setenv("PIVOT_BACKUP_TICK", "0", 1);
  EXPECT_EQ(load("backup_tick: {cpu: 1}\n").backup_tick.cpu, 0);
  setenv("PIVOT_BACKUP_TICK", "one", 1);
  EXPECT_THROW(load("backup_tick: {cpu: 1}\n"), ConfigError);
  unsetenv("PIVOT_BACKUP_TICK");
  setenv("PIVOT_PLACEMENT", "off", 1);  // a pinned SCHED_FIFO thread is a placement
  EXPECT_EQ(load("backup_tick: {cpu: 1}\n").backup_tick.cpu, -1);
  if (placement)
    setenv("PIVOT_PLACEMENT", saved.c_str(), 1);
  else
    unsetenv("PIVOT_PLACEMENT");
}

TEST(BackedUpTickSchedule, TheSecondIntakeSplitsTheLanesTakesBothOrIsOff) {
  const std::string path = testing::TempDir() + "plant_second_intake.yaml";
  auto load = [&](const std::string& extra) {
    std::ofstream(path) << "robot: " << resolve_config("robot.yaml") << "\n" << extra;
    return load_plant_service_config(path);
  };
  unsetenv("PIVOT_SECOND_INTAKE");
  BackupTickConfig t = load("backup_tick: {cpu: 1}\n").backup_tick;
  EXPECT_TRUE(t.second_intake && t.split_lanes) << "the default: each lane through its own intake";
  t = load("backup_tick: {cpu: 1, second_intake: all}\n").backup_tick;
  EXPECT_TRUE(t.second_intake && !t.split_lanes);
  EXPECT_FALSE(load("backup_tick: {cpu: 1, second_intake: off}\n").backup_tick.second_intake);
  EXPECT_THROW(load("backup_tick: {cpu: 1, second_intake: both}\n"), ConfigError);
  setenv("PIVOT_SECOND_INTAKE", "all", 1);
  t = load("backup_tick: {cpu: 1, second_intake: lanes}\n").backup_tick;
  EXPECT_TRUE(t.second_intake && !t.split_lanes);
  setenv("PIVOT_SECOND_INTAKE", "off", 1);
  EXPECT_FALSE(load("backup_tick: {cpu: 1}\n").backup_tick.second_intake);
  setenv("PIVOT_SECOND_INTAKE", "sometimes", 1);
  EXPECT_THROW(load("backup_tick: {cpu: 1}\n"), ConfigError);
  unsetenv("PIVOT_SECOND_INTAKE");
}

TEST(BackedUpTickSchedule, LaneBsSensorSamplesArePacedWokenOrWrittenByTheTick) {
  const std::string path = testing::TempDir() + "plant_lane_b_sensors.yaml";
  auto load = [&](const std::string& extra) {
    std::ofstream(path) << "robot: " << resolve_config("robot.yaml") << "\n" << extra;
    return load_plant_service_config(path).backup_tick.lane_b_sensors;
  };
  unsetenv("PIVOT_LANE_B_SENSORS");
  EXPECT_EQ(load("backup_tick: {cpu: 1}\n"), LaneBSensors::Paced) << "the default: from the backup's core, paced by the tick";
  EXPECT_EQ(load("backup_tick: {cpu: 1, lane_b_sensors: woken}\n"), LaneBSensors::Woken);
  EXPECT_EQ(load("backup_tick: {cpu: 1, lane_b_sensors: tick}\n"), LaneBSensors::Tick);
  EXPECT_THROW(load("backup_tick: {cpu: 1, lane_b_sensors: core1}\n"), ConfigError);
  setenv("PIVOT_LANE_B_SENSORS", "tick", 1);
  EXPECT_EQ(load("backup_tick: {cpu: 1, lane_b_sensors: paced}\n"), LaneBSensors::Tick);
  setenv("PIVOT_LANE_B_SENSORS", "later", 1);
  EXPECT_THROW(load("backup_tick: {cpu: 1}\n"), ConfigError);
  unsetenv("PIVOT_LANE_B_SENSORS");
}

TEST(SimControlHandler, RefusesWhatItCannotDoAndKeepsTheState) {
  Stage s;
  SimControlSample reset = sim(SimCommand::Reset);
  reset.initial_state = "no-such-state";
  EXPECT_FALSE(s.stage->control(reset, 0));
  SimControlSample push = sim(SimCommand::Push);
  push.push_force = Eigen::Vector3d(6000, 0, 0);  // above 5000 N
  push.push_duration = 0.1;
  s.stage->control(push, 0);
  push.push_force = Eigen::Vector3d(100, 0, 0);
  push.push_duration = 11;  // above 10 s
  s.stage->control(push, 0);
  push.push_duration = 0.1;
  push.push_body = 99;
  s.stage->control(push, 0);
  push.push_force(0) = std::numeric_limits<double>::infinity();
  push.push_body = 0;
  s.stage->control(push, 0);
  s.stage->control(sim(SimCommand::SetClock), 0);  // no mode
  SimControlSample unknown = sim(SimCommand::Unknown);
  unknown.raw_command = 42;
  s.stage->begin_cycle();
  s.stage->control(unknown, 0);
  EXPECT_EQ(s.stage->counters().rejected, 7u);
  EXPECT_EQ(s.stage->counters().flooded, 0u);
  EXPECT_EQ(s.errors.back(), "rejected SimControl: unknown command 42");
  EXPECT_EQ(s.stage->current_state(), "walking");
  EXPECT_FALSE(s.stage->lockstep());
}

TEST(SimControlHandler, RefusesAPushAboveTheImpulseLimit) {
  Stage s;
  SimControlSample push = sim(SimCommand::Push);
  push.push_force = Eigen::Vector3d(5000, 0, 0);
  push.push_duration = 10;  // 50,000 N s: each bound alone would let it through
  EXPECT_FALSE(s.stage->control(push, 0));
  EXPECT_NE(s.errors.back().find("above the impulse limit of 200"), std::string::npos) << s.errors.back();
  push.push_force = Eigen::Vector3d(0, 1000, 0);
  push.push_duration = 0.21;  // 210 N s
  s.stage->begin_cycle();
  s.stage->control(push, 0);
  EXPECT_EQ(s.stage->counters().rejected, 2u);
  push.push_duration = 0.19;  // 190 N s: accepted
  s.stage->begin_cycle();
  s.stage->control(push, 0);
  EXPECT_EQ(s.stage->counters().rejected, 2u);
}

TEST(SimControlHandler, PushesTheNamedBodyAndSwitchesTheClock) {
  // A push on the torso changes the angular momentum about the pivot by the moment of its
  // impulse (the ground force acts at the pivot; gravity is the same in both runs) [PA eq. 1].
  Stage pushed, still;
  SimControlSample push = sim(SimCommand::Push);
  push.push_force = Eigen::Vector3d(300, 100, 0);
  push.push_duration = 0.01;
  push.push_body = 0;  // the torso
  pushed.stage->control(push, 0);
  Eigen::Vector3d expected_world = Eigen::Vector3d::Zero();
  for (int i = 0; i < 10; ++i) {
    const PlantSample before = pushed.stage->sample();
    for (Stage* s : {&pushed, &still}) {
      s->stage->offer(command(s->stage->seq(), CommandMode::Zero), 0.001 * i);
      s->stage->tick(0.001 * i);
    }
    const Eigen::Vector3d r = (before.truth.bodies[0].p + pushed.stage->sample().truth.bodies[0].p) / 2 - before.truth.frame.origin;
    expected_world += r.cross(push.push_force) * 0.001;
  }
  const StanceFrame frame = pushed.stage->sample().truth.frame;
  const Eigen::Vector3d dL = pushed.stage->sample().truth.angular_momentum - still.stage->sample().truth.angular_momentum;
  const Eigen::Vector3d expected = frame.pseudo_from_world(expected_world);
  EXPECT_LT((dL - expected).norm(), 0.02 * expected.norm()) << "dL " << dL.transpose() << " expected " << expected.transpose();
  SimControlSample clock = sim(SimCommand::SetClock);
  clock.lockstep = true;
  pushed.stage->control(clock, 0.02);
  EXPECT_TRUE(pushed.stage->lockstep());
}

TEST(EStopLatch, LatchesUntilAReleaseAndNotesWhatChangesNothing) {
  EStopLatch e;
  EStopSample s;
  s.sender = "pivot estop";
  s.reason = "hand on the button";
  s.engage = false;
  EXPECT_FALSE(e.apply(s, 0.0).changed);  // a release while not engaged
  s.engage = true;
  const auto r = e.apply(s, 1.0);
  EXPECT_TRUE(r.changed);
  EXPECT_NE(r.message.find("hand on the button"), std::string::npos);
  EXPECT_TRUE(e.engaged());
  EXPECT_FALSE(e.apply(s, 2.0).changed);  // engaged again: nothing changes
  EXPECT_EQ(e.since(), 1.0);
  s.engage = false;
  EXPECT_TRUE(e.apply(s, 3.0).changed);
  EXPECT_FALSE(e.engaged());
  EXPECT_EQ(e.engages(), 1u);
  EXPECT_EQ(e.releases(), 1u);
}

TEST(PlantStage, AnEStopDampsEveryTickWhateverCommandComesUntilItsRelease) {
  Stage s;
  s.stage->offer(command(s.stage->seq()), 0.0);
  s.stage->tick(0.001);
  EStopSample e;
  e.sender = "operator";
  s.stage->estop(e, 0.0015);
  EXPECT_TRUE(s.stage->estopped());
  EXPECT_TRUE(s.stage->degraded());
  for (int i = 0; i < 5; ++i) {  // fresh, valid commands, and a late one: all ignored
    s.stage->offer(command(s.stage->seq(), CommandMode::Torque, 100), 0.002 + 0.001 * i);
    s.stage->tick(0.002 + 0.001 * i);
    EXPECT_TRUE(s.stage->sample().truth.estopped);
  }
  EXPECT_EQ(s.stage->counters().estop_ticks, 5u);
  // Damping: the applied torque is -k * the joint velocity, never the commanded 100 N m.
  EXPECT_LT(s.stage->sample().truth.applied_torque.cwiseAbs().maxCoeff(), 100.0);
  SimControlSample reset;
  reset.command = SimCommand::Reset;
  s.stage->control(reset, 0.01);
  EXPECT_TRUE(s.stage->estopped());  // a reset does not release it
  e.engage = false;
  s.stage->estop(e, 0.011);
  s.stage->offer(command(s.stage->seq(), CommandMode::Torque, 7), 0.012);
  s.stage->tick(0.012);
  EXPECT_FALSE(s.stage->sample().truth.estopped);
  EXPECT_EQ(s.stage->counters().estop_ticks, 5u);
  EXPECT_TRUE(
      std::any_of(s.errors.begin(), s.errors.end(), [](const std::string& m) { return m.find("E-STOP ENGAGED") != std::string::npos; }));
}

TEST(PlantServiceConfig, LockstepClearsThePlacementAndTheBackupTickRealTimeKeepsThem) {
  PlantServiceConfig c;
  c.placement.cpus = {0};
  c.placement.fifo_priority = 80;
  c.placement.receive_fifo_priority = 90;
  c.placement.lock_memory = true;
  c.backup_tick.cpu = 1;
  c.lockstep = false;
  PlantServiceConfig realtime = c;
  EXPECT_FALSE(clear_placement_in_lockstep(realtime));
  EXPECT_EQ(realtime.placement.cpus, std::vector<int>{0});
  EXPECT_EQ(realtime.backup_tick.cpu, 1);
  c.lockstep = true;
  EXPECT_TRUE(clear_placement_in_lockstep(c));
  EXPECT_TRUE(c.placement.cpus.empty());
  EXPECT_EQ(c.placement.fifo_priority, 0);
  EXPECT_EQ(c.placement.receive_fifo_priority, 0);
  EXPECT_FALSE(c.placement.lock_memory);
  EXPECT_EQ(c.backup_tick.cpu, -1);
  EXPECT_FALSE(clear_placement_in_lockstep(c)) << "nothing left to clear";
}

TEST(PlantServiceConfig, ContactOptionOverridesThePlantFileAndRefusesAnythingElse) {
  PlantServiceConfig c;
  c.physics.contact = ContactModel::Frictional;
  PlantOptions o;
  o.contact = "pinned";
  apply_plant_options(c, o);
  EXPECT_EQ(c.physics.contact, ContactModel::Pinned);
  o.contact = "frictional";
  apply_plant_options(c, o);
  EXPECT_EQ(c.physics.contact, ContactModel::Frictional);
  o.contact = "sticky";
  EXPECT_THROW(apply_plant_options(c, o), ConfigError);
  EXPECT_EQ(c.physics.contact, ContactModel::Frictional) << "a refused option changes nothing";
}

TEST(PlantServiceConfig, NoiseOptionLoadsANoiseFileOverThePlantFilesNoise) {
  PlantServiceConfig c;
  EXPECT_FALSE(c.physics.noise.enabled());
  PlantOptions o;
  o.noise = "noise/consumer.yaml";  // deploy/config/noise/
  apply_plant_options(c, o);
  EXPECT_TRUE(c.physics.noise.enabled());
  EXPECT_DOUBLE_EQ(c.physics.noise.orientation_bias, 0.0087);
  o.noise = "no_such_noise.yaml";
  EXPECT_THROW(apply_plant_options(c, o), ConfigError);
}
