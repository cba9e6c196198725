// The plant's clock and threads (common/plant, pivot/plant/plant_tick_server.hpp) on a fake
// transport, case by case: lockstep answers step the plant one sample at a time, an unanswered
// sample goes out again, real time never ticks faster than its rate, a SimControl switches the
// clock either way and the ticks go on.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "pivot/plant/plant_tick_server.hpp"
#include "test_support.hpp"

using namespace pivot;
using namespace std::chrono;

namespace {

const InitialStates& states() {
  static const InitialStates s = load_initial_states(resolve_config("initial_states.yaml"), test::robot());
  return s;
}

// Answers every sample it writes with a 5 N m command, once (unless told not to); hands the
// stage the SimControls queued for it at the next cycle.
struct FakeTransport final : PlantTransport {
  PlantStage* stage = nullptr;
  PlantTickServer* server = nullptr;
  bool answer = true;
  bool second = false;                        // the second intake brings every answer too
  std::optional<JointCommandSample> relayed;  // under out: its copy of the newest answer
  std::uint64_t command_seq = 0;
  std::vector<SimControlSample> controls;                           // under inputs
  std::vector<std::pair<std::size_t, SimControlSample>> scheduled;  // each queued once this many samples are out
  std::mutex inputs, out;
  std::vector<std::uint64_t> written;       // under out: the seq of each sample written
  std::optional<std::uint64_t> unanswered;  // under out

  std::unique_lock<std::mutex> lock_inputs() override { return std::unique_lock(inputs); }
  void take_controls() override {
    for (auto it = scheduled.begin(); it != scheduled.end();)
      if (count() >= it->first)
        controls.push_back(it->second), it = scheduled.erase(it);
      else
        ++it;
    stage->begin_cycle();
    for (const SimControlSample& c : controls)
      if (stage->control(c, 0.0)) server->publish();
    controls.clear();
  }
  void heartbeat() override {}
  JointCommandSample make(std::uint64_t sensor_seq) {
    JointCommandSample c;
    c.seq = ++command_seq;
    c.sensor_seq = sensor_seq;
    c.mode = CommandMode::Torque;
    c.torque = JointVector::Constant(5);
    c.sender = "test";
    c.writer = 1;
    c.writer_rank = 2;
    return c;
  }
  std::optional<JointCommandSample> take_command() override {
    const std::lock_guard l(out);
    if (!answer || !unanswered) return std::nullopt;
    unanswered.reset();
    return own_copy;
  }
  std::optional<JointCommandSample> take_second_intake() override {
    const std::lock_guard l(out);
    auto c = relayed;
    relayed.reset();
    return c;
  }
  void write(const PlantSample& s) override {
    const std::lock_guard l(out);
    written.push_back(s.truth.seq);
    unanswered = s.truth.seq;
    own_copy = make(s.truth.seq);
    if (second) relayed = own_copy;
  }
  JointCommandSample own_copy;
  void deliver_inputs(milliseconds d) override { std::this_thread::sleep_for(d); }
  void wait_for_command(nanoseconds d) override { std::this_thread::sleep_for(std::min<nanoseconds>(d, microseconds(100))); }
  std::size_t count() {
    const std::lock_guard l(out);
    return written.size();
  }
  std::vector<std::uint64_t> seqs() {
    const std::lock_guard l(out);
    return written;
  }
};

struct Rig {
  explicit Rig(bool lockstep, bool listener = false) {
    cfg.lockstep = lockstep;
    cfg.lockstep_resend_s = 0.01;
    stage = std::make_unique<PlantStage>(cfg, test::robot(), states(), nullptr);
    server = std::make_unique<PlantTickServer>(
        cfg, *stage, io, [] { return 0.0; }, listener);
    io.stage = stage.get();
    io.server = server.get();
  }
  // Runs until `n` samples are written (bounded: at most 5 s).
  void run_until(std::size_t n) {
    server->run(5.0, [&] { return io.count() >= n; });
  }
  PlantServiceConfig cfg;
  FakeTransport io;
  std::unique_ptr<PlantStage> stage;
  std::unique_ptr<PlantTickServer> server;
};

void expect_consecutive(const std::vector<std::uint64_t>& seqs) {
  for (std::size_t i = 1; i < seqs.size(); ++i) ASSERT_EQ(seqs[i], seqs[i - 1] + 1) << "sample " << i;
}

SimControlSample set_clock(bool lockstep) {
  SimControlSample s;
  s.command = SimCommand::SetClock;
  s.raw_command = static_cast<int>(SimCommand::SetClock);
  s.lockstep = lockstep;
  return s;
}

}  // namespace

TEST(PlantTickServer, InLockstepEachAnswerStepsThePlantAndTheNextSampleGoesOut) {
  Rig r(true);
  r.run_until(50);
  const std::vector<std::uint64_t> seqs = r.io.seqs();
  ASSERT_GE(seqs.size(), 50u);
  EXPECT_EQ(seqs.front(), 0u);
  expect_consecutive(seqs);
  EXPECT_EQ(r.stage->counters().steps, seqs.size() - 1) << "one physics step per answered sample";
}

TEST(PlantTickServer, InLockstepAnUnansweredSampleGoesOutAgain) {
  Rig r(true);
  r.io.answer = false;
  r.server->run(0.1, [] { return false; });
  const std::vector<std::uint64_t> seqs = r.io.seqs();
  ASSERT_GE(seqs.size(), 3u) << "written at the start and again every 10 ms unanswered";
  EXPECT_TRUE(std::all_of(seqs.begin(), seqs.end(), [](std::uint64_t s) { return s == 0; })) << "the same sample, never a step";
  EXPECT_EQ(r.stage->counters().steps, 0u);
}

TEST(PlantTickServer, InLockstepTheSecondIntakesAnswersStepThePlantToo) {
  Rig r(true, true);    // listener delivery, as the plant service: a plant switched to lockstep at run time
  r.io.answer = false;  // its own intake takes lane a's answers only: none here
  r.io.second = true;   // lane b's through the relay
  r.run_until(30);
  const std::vector<std::uint64_t> seqs = r.io.seqs();
  ASSERT_GE(seqs.size(), 30u);
  expect_consecutive(seqs);
  EXPECT_GE(r.stage->counters().steps, 29u) << "each sample answered through the second intake";
  EXPECT_GE(r.stage->intake_duplicates().second_passed(), 29u);
}

TEST(PlantTickServer, InRealTimeTicksNeverComeFasterThanTheRate) {
  Rig r(false);
  const auto t0 = steady_clock::now();
  r.run_until(51);
  const double elapsed = duration<double>(steady_clock::now() - t0).count();
  const std::vector<std::uint64_t> seqs = r.io.seqs();
  expect_consecutive(seqs);
  EXPECT_GE(elapsed, 0.049) << "50 ticks at 1 kHz take at least 50 periods";
  EXPECT_GE(r.stage->counters().steps, 40u) << "each tick stepped with the command answering the sample before";
  EXPECT_EQ(r.server->ticks_by_backup(), 0u) << "no backup configured";
  EXPECT_EQ(r.server->samples_out(), seqs.size());
}

TEST(PlantTickServer, InRealTimeATickTakesTheSecondIntakesAnswersWhenItsOwnIntakeBringsNone) {
  Rig r(false);
  r.io.answer = false;  // the plant's own receive path stalled
  r.io.second = true;   // the relay on the other core brings every answer
  r.run_until(61);
  const PlantStageCounters c = r.stage->counters();
  EXPECT_GE(c.steps, 50u);
  EXPECT_EQ(c.fallbacks, 0u) << "every tick had an answer, from the second intake";
  EXPECT_GE(r.stage->intake_duplicates().second_passed(), 50u);
  EXPECT_EQ(r.stage->intake_duplicates().duplicates(), 0u);
}

TEST(PlantTickServer, InRealTimeACommandBroughtByBothIntakesCountsOnce) {
  Rig r(false);
  r.io.second = true;
  r.run_until(61);
  const IntakeDuplicates& d = r.stage->intake_duplicates();
  EXPECT_GE(d.duplicates(), 50u) << "the own intake takes each answer first (offer_commands), the relay's copy is the second";
  EXPECT_EQ(d.second_passed(), 0u);
  EXPECT_EQ(r.stage->counters().fallbacks, 0u);
}

TEST(PlantTickServer, ASimControlSwitchesTheClockEitherWayAndTheTicksGoOn) {
  Rig r(true);
  r.io.scheduled = {{20, set_clock(false)}, {60, set_clock(true)}};
  bool was_realtime = false;
  r.server->run(5.0, [&] {
    if (!r.stage->lockstep()) was_realtime = true;
    return r.io.count() >= 100;
  });
  EXPECT_TRUE(was_realtime) << "the clock switched to real time";
  EXPECT_TRUE(r.stage->lockstep()) << "and back to lockstep";
  const std::vector<std::uint64_t> seqs = r.io.seqs();
  ASSERT_GE(seqs.size(), 100u);
  EXPECT_GE(r.stage->counters().steps, 90u) << "the ticks went on through both switches";
}
