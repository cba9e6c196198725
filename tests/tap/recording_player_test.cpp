// The timeline of a played recording (common/tap/include/pivot/tap/recording_player.hpp), case
// by case: a fake clock, messages as (log time, channel).
#include <gtest/gtest.h>

#include <cmath>

#include "pivot/tap/recording_player.hpp"

using pivot::tap::RecordingPlayer;

namespace {
constexpr std::uint16_t kTruth = 1, kStatus = 2;
constexpr std::uint64_t kMs = 1000000;
// 1 s of ground truth at 1 kHz (t = 0 .. 999 ms) and a heartbeat every 100 ms, in file order
// out of time order for the heartbeats.
std::vector<RecordingPlayer::Entry> recording() {
  std::vector<RecordingPlayer::Entry> e;
  for (std::uint64_t i = 0; i < 1000; ++i) e.push_back({1000 * kMs + i * kMs, kTruth});
  for (std::uint64_t i = 10; i-- > 0;) e.push_back({1000 * kMs + i * 100 * kMs, kStatus});
  return e;
}
std::vector<std::uint64_t> times(const RecordingPlayer& p, const std::vector<std::size_t>& idx) {
  std::vector<std::uint64_t> t;
  for (auto i : idx) t.push_back((p.entries()[i].log_time_ns - 1000 * kMs) / kMs);
  return t;
}
}  // namespace

TEST(RecordingPlayer, PlaysInLogTimeOrderAtTheClocksPace) {
  RecordingPlayer p(recording(), 10.0);
  EXPECT_DOUBLE_EQ(p.duration_s(), 0.999);
  EXPECT_EQ(times(p, p.due(10.0)), (std::vector<std::uint64_t>{0, 0})) << "the first tick and the first heartbeat";
  const auto next = p.due(10.0105);
  ASSERT_EQ(next.size(), 10u) << "ticks 1..10 ms";
  EXPECT_EQ(times(p, next).front(), 1u);
  EXPECT_EQ(times(p, next).back(), 10u);
  EXPECT_TRUE(p.due(10.0105).empty()) << "nothing twice";
  EXPECT_NEAR(p.position_s(10.0105), 0.0105, 1e-9);
}

TEST(RecordingPlayer, AThinnedChannelGivesOnlyItsNewestOfABatch) {
  RecordingPlayer p(recording(), 0.0);
  p.set_thinned(kTruth);
  const auto batch = times(p, p.due(0.35));
  EXPECT_EQ(batch, (std::vector<std::uint64_t>{0, 100, 200, 300, 350})) << "every heartbeat, the newest tick";
}

TEST(RecordingPlayer, PausedGivesNothingAndPlaysOnFromWhereItStopped) {
  RecordingPlayer p(recording(), 0.0);
  p.due(0.1);
  p.pause(0.1);
  EXPECT_TRUE(p.paused());
  EXPECT_TRUE(p.due(5.0).empty());
  EXPECT_NEAR(p.position_s(5.0), 0.1, 1e-9);
  p.play(5.0);
  const auto t = times(p, p.due(5.0025));
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t.front(), 101u);
  EXPECT_EQ(t.back(), 102u);
}

TEST(RecordingPlayer, SpeedScalesThePaceAndKeepsThePosition) {
  RecordingPlayer p(recording(), 0.0);
  p.due(0.1);
  p.set_speed(4, 0.1);
  EXPECT_NEAR(p.position_s(0.1), 0.1, 1e-9);
  EXPECT_NEAR(p.position_s(0.15), 0.3, 1e-9) << "4 recording seconds per second";
  EXPECT_THROW(p.set_speed(0, 0.2), std::invalid_argument);
  EXPECT_THROW(p.set_speed(21, 0.2), std::invalid_argument);
  EXPECT_THROW(p.set_speed(std::nan(""), 0.2), std::invalid_argument);
  EXPECT_DOUBLE_EQ(p.speed(), 4);
}

TEST(RecordingPlayer, SeekGivesTheStateThereThenPlaysOn) {
  RecordingPlayer p(recording(), 0.0);
  p.due(0.8);
  p.seek(0.25, 0.8);
  EXPECT_EQ(times(p, p.due(0.8)), (std::vector<std::uint64_t>{200, 250})) << "the newest heartbeat and tick at or before 250 ms";
  EXPECT_EQ(times(p, p.due(0.801)), (std::vector<std::uint64_t>{251}));
  p.seek(-3, 1.0);
  EXPECT_EQ(times(p, p.due(1.0)), (std::vector<std::uint64_t>{0, 0})) << "clamped to the start";
  p.pause(1.0);
  p.seek(99, 1.0);
  EXPECT_EQ(times(p, p.due(1.0)), (std::vector<std::uint64_t>{900, 999})) << "clamped to the end; paused, the state still comes";
  EXPECT_TRUE(p.due(2.0).empty());
  EXPECT_TRUE(p.paused());
}

TEST(RecordingPlayer, StepMovesTickByTickAndPauses) {
  RecordingPlayer p(recording(), 0.0);
  p.set_step_channel(kTruth);
  p.due(0.5);
  p.step(1, 0.5);
  EXPECT_TRUE(p.paused());
  EXPECT_EQ(times(p, p.due(0.6)), (std::vector<std::uint64_t>{500, 501}));
  p.step(-3, 0.7);
  EXPECT_EQ(times(p, p.due(0.7)), (std::vector<std::uint64_t>{400, 498}));
  p.step(-5000, 0.7);
  EXPECT_EQ(times(p, p.due(0.7)), (std::vector<std::uint64_t>{0, 0})) << "clamped to the first tick";
  p.step(5000, 0.7);
  EXPECT_EQ(times(p, p.due(0.7)), (std::vector<std::uint64_t>{900, 999})) << "clamped to the last";
}

TEST(RecordingPlayer, AtTheEndItPausesAndPlayStartsAgain) {
  RecordingPlayer p(recording(), 0.0);
  EXPECT_EQ(p.due(5.0).size(), 1010u);
  EXPECT_TRUE(p.at_end());
  EXPECT_TRUE(p.paused());
  EXPECT_TRUE(p.due(6.0).empty());
  p.play(6.0);
  EXPECT_FALSE(p.at_end());
  EXPECT_EQ(times(p, p.due(6.0)), (std::vector<std::uint64_t>{0, 0})) << "from the start again";
}

TEST(RecordingPlayer, ControlTextIsParsedWholeOrRefused) {
  RecordingPlayer p(recording(), 0.0);
  p.set_step_channel(kTruth);
  p.control("pause", 0.1);
  EXPECT_TRUE(p.paused());
  p.control("speed 2.5", 0.1);
  EXPECT_DOUBLE_EQ(p.speed(), 2.5);
  p.control("seek 0.5", 0.1);
  EXPECT_NEAR(p.position_s(0.1), 0.5, 1e-9);
  p.control("step -1", 0.1);
  EXPECT_NEAR(p.position_s(0.1), 0.499, 1e-9);
  p.control("play", 0.1);
  EXPECT_FALSE(p.paused());
  for (const char* bad : {"", "jump", "seek", "seek x", "seek 1x", "seek nan", "seek inf", "step 1.5", "speed 100", "play now", "seek 1 2"})
    EXPECT_THROW(p.control(bad, 0.2), std::invalid_argument) << "'" << bad << "'";
  EXPECT_THROW(p.control(std::string(65, 'a'), 0.2), std::invalid_argument);
  EXPECT_NE(p.state_json(0.2).find("\"duration_s\":0.999"), std::string::npos) << p.state_json(0.2);
}

TEST(RecordingPlayer, AnEmptyRecordingGivesNothing) {
  RecordingPlayer p({}, 0.0);
  EXPECT_TRUE(p.due(1.0).empty());
  p.seek(1, 1.0);
  p.step(1, 1.0);
  p.play(1.0);
  EXPECT_EQ(p.duration_s(), 0);
}
