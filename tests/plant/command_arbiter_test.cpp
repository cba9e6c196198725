// The plant's command arbitration, case by case (common/plant/include/pivot/plant/command_arbiter.hpp).
#include <gtest/gtest.h>

#include <limits>

#include "pivot/plant/command_arbiter.hpp"

using namespace pivot;

namespace {

JointCommandSample torque_command(std::uint64_t sensor_seq, double value = 10, const std::string& sender = "mpc") {
  JointCommandSample c;
  c.sensor_seq = sensor_seq;
  c.mode = CommandMode::Torque;
  c.torque = JointVector::Constant(value);
  c.sender = sender;
  c.writer_rank = 2;  // the primary partition's
  return c;
}

const JointVector kVelocity = JointVector::Constant(0.5);

}  // namespace

TEST(CommandArbiter, HoldsUntilTheFirstCommand) {
  CommandArbiter a(ArbiterConfig{});
  EXPECT_EQ(a.tick(0, 0, 0.0, kVelocity).source, TickSource::Hold);
  EXPECT_EQ(a.tick(0, 0, 5.0, kVelocity).source, TickSource::Hold);  // no watchdog before any command
  EXPECT_TRUE(a.offer(torque_command(3), 3, 5.0).accepted);
  const TickDecision d = a.tick(3, 0, 5.0005, kVelocity);
  EXPECT_EQ(d.source, TickSource::Command);
  EXPECT_EQ(d.torque, JointVector::Constant(10));
}

TEST(CommandArbiter, RefusesGarbage) {
  CommandArbiter a(ArbiterConfig{});
  JointCommandSample c = torque_command(1);
  c.torque(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.offer(c, 1, 0).refusal, Refusal::NonFinite);
  c = torque_command(1, 1001);  // > 4 x 250
  EXPECT_EQ(a.offer(c, 1, 0).refusal, Refusal::OutOfRange);
  c = torque_command(1);
  c.mode = CommandMode::Unknown;
  c.raw_mode = 9;
  const CommandVerdict v = a.offer(c, 1, 0);
  EXPECT_EQ(v.refusal, Refusal::BadMode);
  EXPECT_NE(v.reason.find("9"), std::string::npos);
  c = torque_command(1);
  c.mode = CommandMode::Damping;
  c.damping_gain = 1e6;  // a huge damping gain is a torque spike by another name
  EXPECT_EQ(a.offer(c, 1, 0).refusal, Refusal::DampingGain);
  EXPECT_EQ(a.counters().refused_invalid, 4u);
  EXPECT_FALSE(a.has_command());
  EXPECT_EQ(a.tick(1, 0, 0, kVelocity).source, TickSource::Hold);
}

TEST(CommandArbiter, AcceptsAndFlagsTorquesBetweenTheLimitAndTheRejectLimit) {
  CommandArbiter a(ArbiterConfig{});
  const CommandVerdict v = a.offer(torque_command(1, 300), 1, 0);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(v.clamped);
  EXPECT_EQ(a.counters().clamped, 1u);
}

TEST(CommandArbiter, RefusesAnswersToSamplesFromTheFuture) {
  CommandArbiter a(ArbiterConfig{});
  const CommandVerdict v = a.offer(torque_command(101), 100, 0);
  EXPECT_EQ(v.refusal, Refusal::Future);
  EXPECT_EQ(a.counters().refused_future, 1u);
  EXPECT_FALSE(a.has_command());
}

TEST(CommandArbiter, RefusesAnswersToSamplesOlderThanTheTimeout) {
  CommandArbiter a(ArbiterConfig{});                                     // 20 ms at 1 ms per sample
  EXPECT_TRUE(a.offer(torque_command(80), 100, 0).accepted);             // 20 ms: at the limit
  EXPECT_EQ(a.offer(torque_command(79), 100, 0).refusal, Refusal::Old);  // 21 ms
  EXPECT_EQ(a.counters().refused_old, 1u);
}

TEST(CommandArbiter, WatchdogDampsWhenCommandsStopAndRecovers) {
  CommandArbiter a(ArbiterConfig{});
  a.offer(torque_command(1), 1, 1.0);
  EXPECT_EQ(a.tick(21, 0, 1.020, kVelocity).source, TickSource::Command);  // 20 samples on: at the limit
  EXPECT_EQ(a.tick(1, 0, 5.0, kVelocity).source, TickSource::Command);     // the plant held up 4 s, no new sample: fresh
  const TickDecision d = a.tick(22, 0, 1.021, kVelocity);
  EXPECT_EQ(d.source, TickSource::Watchdog);
  EXPECT_TRUE(d.entered_fallback);
  EXPECT_EQ(d.torque, -10 * kVelocity);
  EXPECT_FALSE(a.tick(30, 0, 1.03, kVelocity).entered_fallback);  // reported once
  a.offer(torque_command(31), 31, 1.031);
  const TickDecision back = a.tick(31, 0, 1.031, kVelocity);
  EXPECT_EQ(back.source, TickSource::Command);
  EXPECT_TRUE(back.left_fallback);
  EXPECT_EQ(a.counters().watchdog_ticks, 2u);
}

// A damping's transit report: per sender, how long its answers that came during the damping
// (and the kTransitReportTicks ticks after it) were in transit: held in the plant's intake
// (computed in time, received late) or late from their senders. Reported once.
TEST(CommandArbiter, ADampingReportsTheLongestTransitOfEachSendersAnswers) {
  CommandArbiter a(ArbiterConfig{});
  const auto stamped = [](std::uint64_t seq, std::int64_t computed_ms, std::int64_t received_ms, const std::string& sender = "mpc") {
    JointCommandSample c = torque_command(seq, 10, sender);
    c.writer = sender == "mpc" ? 1 : 2;  // two DDS writers
    c.stamp_ns = computed_ms * 1'000'000;
    c.received_ns = received_ms * 1'000'000;
    return c;
  };
  a.offer(stamped(1, 1001, 1001), 1, 1.001);
  a.offer(stamped(1, 1001, 1090, "mpc-b"), 1, 1.001);  // before the damping: not counted
  EXPECT_TRUE(a.tick(22, 0, 1.022, kVelocity).entered_fallback);
  // The backlog of a stalled intake: answers computed at once, received 25 ms later (2 too old)
  EXPECT_EQ(a.offer(stamped(2, 1002, 1027), 27, 1.027).refusal, Refusal::Old);
  EXPECT_TRUE(a.offer(stamped(26, 1026, 1027), 27, 1.027).accepted);
  const TickDecision back = a.tick(27, 0, 1.027, kVelocity);
  EXPECT_TRUE(back.left_fallback);
  EXPECT_TRUE(back.damping_transits_s.empty());         // the other sender's backlog may still be coming
  a.offer(stamped(3, 1003, 1027, "mpc-b"), 27, 1.027);  // it is: 24 ms
  a.offer(stamped(26, 1026, 1027, "mpc-b"), 27, 1.027);
  for (std::uint64_t n = 28; n < 27 + kTransitReportTicks; ++n)
    EXPECT_TRUE(a.tick(n, 0, 1.0 + n * 1e-3, kVelocity).damping_transits_s.empty());
  a.offer(stamped(30, 1030, 1031), 31, 1.031);  // 1 ms, within the report's ticks
  const TickDecision report = a.tick(27 + kTransitReportTicks, 0, 1.032, kVelocity);
  ASSERT_EQ(report.damping_transits_s.size(), 2u);
  EXPECT_EQ(report.damping_transits_s[0].first, "mpc");
  EXPECT_NEAR(report.damping_transits_s[0].second, 0.025, 1e-9);  // its longest
  EXPECT_EQ(report.damping_transits_s[1].first, "mpc-b");
  EXPECT_NEAR(report.damping_transits_s[1].second, 0.024, 1e-9);
  a.offer(stamped(33, 1033, 1090), 33, 1.033);                              // after the report: not counted anywhere
  EXPECT_TRUE(a.tick(33, 0, 1.033, kVelocity).damping_transits_s.empty());  // reported once
  // A damping that begins before the last one's report is due reports that one at its entry
  EXPECT_TRUE(a.tick(60, 0, 1.060, kVelocity).entered_fallback);
  a.offer(stamped(61, 1061, 1062), 61, 1.062);
  EXPECT_TRUE(a.tick(61, 0, 1.062, kVelocity).left_fallback);
  const TickDecision next = a.tick(90, 0, 1.090, kVelocity);
  EXPECT_TRUE(next.entered_fallback);
  ASSERT_EQ(next.damping_transits_s.size(), 1u);
  EXPECT_NEAR(next.damping_transits_s[0].second, 0.001, 1e-9);
}

TEST(CommandArbiter, NeverHoldsACommandAcrossTheStanceSwitch) {
  CommandArbiter a(ArbiterConfig{});
  a.offer(torque_command(99), 99, 0.0);
  // Impact: sample 100 is the new stance's first; the newest command answers 99.
  const TickDecision d = a.tick(100, 100, 0.001, kVelocity);
  EXPECT_EQ(d.source, TickSource::StanceSwitch);
  EXPECT_EQ(d.torque, -10 * kVelocity);
  a.offer(torque_command(100, 20), 100, 0.0015);
  EXPECT_EQ(a.tick(100, 100, 0.002, kVelocity).source, TickSource::Command);
  EXPECT_EQ(a.counters().stance_ticks, 1u);
}

TEST(CommandArbiter, AtAnImpactTheOwnersAnticipatedAnswerDrivesUntilTheAnswerComes) {
  CommandArbiter a(ArbiterConfig{});
  JointCommandSample c = torque_command(99);
  c.impact_torque = JointVector::Constant(-40);  // the owner saw the impact coming
  a.offer(c, 99, 0.0);
  EXPECT_FALSE(a.tick(99, 0, 0.0005, kVelocity).impact_anticipated) << "no impact: its own torque";
  // Impact: sample 100 is the new stance's first; the newest command answers 99.
  TickDecision d = a.tick(100, 100, 0.001, kVelocity);
  EXPECT_EQ(d.source, TickSource::Command);
  EXPECT_TRUE(d.impact_anticipated);
  EXPECT_TRUE(d.entered_anticipation);
  EXPECT_EQ(d.anticipation_sender, "mpc");
  EXPECT_EQ(d.anticipation_seq, 99u);
  EXPECT_EQ(d.torque, JointVector::Constant(-40));
  EXPECT_FALSE(d.entered_fallback);
  d = a.tick(101, 100, 0.002, kVelocity);  // still no answer for the new stance
  EXPECT_TRUE(d.impact_anticipated);
  EXPECT_FALSE(d.entered_anticipation);
  a.offer(torque_command(101, -37), 101, 0.0025);
  d = a.tick(102, 100, 0.003, kVelocity);
  EXPECT_FALSE(d.impact_anticipated);
  EXPECT_EQ(d.torque, JointVector::Constant(-37));
  EXPECT_DOUBLE_EQ(d.anticipation_error, 3.0) << "the answer against the anticipation";
  EXPECT_EQ(a.counters().anticipated_ticks, 2u);
  EXPECT_EQ(a.counters().anticipated_impacts, 1u);
  EXPECT_DOUBLE_EQ(a.counters().max_anticipation_error, 3.0);
  EXPECT_EQ(a.counters().stance_ticks, 0u) << "no damping tick";
  EXPECT_LT(a.tick(103, 100, 0.004, kVelocity).anticipation_error, 0) << "measured once";
}

TEST(CommandArbiter, AnAnticipationDrivesOnlyTheFirstTicksOfTheStanceItWasMadeFor) {
  ArbiterConfig cfg;
  cfg.anticipation_samples = 3;
  cfg.anticipation_ticks = 2;
  {
    CommandArbiter a(cfg);
    JointCommandSample c = torque_command(96);
    c.impact_torque = JointVector::Constant(-40);
    a.offer(c, 96, 0.0);
    EXPECT_EQ(a.tick(100, 100, 0.004, kVelocity).source, TickSource::StanceSwitch) << "computed 4 samples before the impact: too old";
  }
  {
    CommandArbiter a(cfg);
    JointCommandSample c = torque_command(97);
    c.impact_torque = JointVector::Constant(-40);
    a.offer(c, 97, 0.0);
    EXPECT_TRUE(a.tick(100, 100, 0.003, kVelocity).impact_anticipated) << "3 samples before: in time";
    EXPECT_TRUE(a.tick(101, 100, 0.004, kVelocity).impact_anticipated);
    const TickDecision d = a.tick(102, 100, 0.005, kVelocity);
    EXPECT_EQ(d.source, TickSource::StanceSwitch) << "beyond anticipation_ticks: damping";
    EXPECT_TRUE(d.entered_fallback);
    EXPECT_EQ(d.torque, -10 * kVelocity);
  }
  {
    CommandArbiter a(cfg);  // a lane far behind: at the stance's first tick its newest command is too old
    JointCommandSample c = torque_command(95);
    a.offer(c, 95, 0.0);
    EXPECT_EQ(a.tick(100, 100, 0.001, kVelocity).source, TickSource::StanceSwitch);
    c = torque_command(98);
    c.impact_torque = JointVector::Constant(-40);
    a.offer(c, 101, 0.0015);  // its anticipation arrives a tick after the impact
    EXPECT_EQ(a.tick(101, 100, 0.002, kVelocity).source, TickSource::StanceSwitch) << "not started after the first tick";
  }
  {
    cfg.anticipation_samples = 0;  // off
    CommandArbiter a(cfg);
    JointCommandSample c = torque_command(99);
    c.impact_torque = JointVector::Constant(-40);
    a.offer(c, 99, 0.0);
    EXPECT_EQ(a.tick(100, 100, 0.001, kVelocity).source, TickSource::StanceSwitch);
  }
}

TEST(CommandArbiter, RefusesAnAnticipatedAnswerBeyondTheLimitOrNotFinite) {
  CommandArbiter a(ArbiterConfig{});
  JointCommandSample c = torque_command(1);
  c.impact_torque = JointVector::Constant(251);  // sent within the limit by any honest controller
  EXPECT_EQ(a.offer(c, 1, 0).refusal, Refusal::OutOfRange);
  c.impact_torque->setConstant(std::numeric_limits<double>::infinity());
  EXPECT_EQ(a.offer(c, 1, 0).refusal, Refusal::NonFinite);
  EXPECT_FALSE(a.has_command());
}

TEST(CommandArbiter, DampingCommandsUseTheirGainOrTheDefault) {
  CommandArbiter a(ArbiterConfig{});
  JointCommandSample c = torque_command(1);
  c.mode = CommandMode::Damping;
  c.damping_gain = 3;
  a.offer(c, 1, 0);
  EXPECT_EQ(a.tick(1, 0, 0, kVelocity).torque, -3 * kVelocity);
  c.damping_gain = 0;  // <= 0: the plant's default
  a.offer(c, 1, 0);
  EXPECT_EQ(a.tick(1, 0, 0, kVelocity).torque, -10 * kVelocity);
  c.mode = CommandMode::Zero;
  a.offer(c, 1, 0);
  EXPECT_EQ(a.tick(1, 0, 0, kVelocity).torque, JointVector::Zero());
  EXPECT_EQ(a.counters().command_damping_ticks, 3u);  // each a tick the joints were not torque-controlled
}

TEST(CommandArbiter, ALateOwnerHandsOverToAnOnTimeStandbyInTheSameTick) {
  ArbiterConfig cfg;
  cfg.ownership.rejoin_samples = 3;
  CommandArbiter a(cfg);
  JointCommandSample p = torque_command(0, 10, "mpc"), b = torque_command(0, 10, "mpc-b");
  p.writer = 1, b.writer = 2;
  p.writer_rank = b.writer_rank = 2;
  double t = 1.0;
  for (std::uint64_t k = 0; k < 5; ++k, t += 0.001) {  // both answer every sample: the first to answer owns
    p.sensor_seq = b.sensor_seq = k;
    EXPECT_FALSE(a.offer(p, k, t).standby);
    EXPECT_TRUE(a.offer(b, k, t + 0.0001).standby);
    const TickDecision d = a.tick(k, 0, t + 0.0009, kVelocity);
    EXPECT_EQ(d.sender, "mpc");
    EXPECT_FALSE(d.source_switch);
  }
  // The primary stops answering at sample 4; the standby answers 5 with another torque.
  b.sensor_seq = 5;
  b.torque = JointVector::Constant(11);
  a.offer(b, 5, t);
  const TickDecision d = a.tick(5, 0, t + 0.0009, kVelocity);
  EXPECT_TRUE(d.source_switch);
  EXPECT_EQ(d.source, TickSource::Command);  // no damping tick: the standby's answer to 5
  EXPECT_EQ(d.sensor_seq, 5u);
  EXPECT_EQ(d.previous_sender, "mpc");
  EXPECT_EQ(d.sender, "mpc-b");
  EXPECT_EQ(d.switch_cause, LostRole::Late);
  EXPECT_NEAR(d.switch_gap_s, 0.0019, 1e-9);  // since the primary's answer to 4
  // 6 good answers in a row, 5 agreeing (sample 5 has none of the owner's to agree with): proven
  // (3 in a row) for the last 2
  EXPECT_EQ(d.switch_proven_answers, 2u);
  EXPECT_EQ(d.switch_standbys_as_late, 0u);  // the standby had sample 5 as soon as the primary was late
  EXPECT_DOUBLE_EQ(d.switch_jump, 1.0);
  EXPECT_DOUBLE_EQ(d.switch_divergence, 0.0);  // both lanes gave 10 N m for sample 4: the jump is the state's
  EXPECT_EQ(a.counters().source_switches, 1u);
  EXPECT_EQ(a.counters().watchdog_ticks, 0u);
  // The primary comes back on time: a standby now, never a second owner.
  p.sensor_seq = b.sensor_seq = 6;
  EXPECT_TRUE(a.offer(p, 6, t + 0.001).standby);
  a.offer(b, 6, t + 0.0011);
  EXPECT_EQ(a.tick(6, 0, t + 0.0019, kVelocity).sender, "mpc-b");
  EXPECT_EQ(a.counters().source_switches, 1u);
  EXPECT_DOUBLE_EQ(a.counters().max_divergence, 1.0);  // 10 against 11 N m on sample 6
}

TEST(CommandArbiter, ASwitchSaysHowMuchOfItsJumpWasTheLanesDifference) {
  ArbiterConfig cfg;
  cfg.ownership.rejoin_samples = 3;
  CommandArbiter a(cfg);
  JointCommandSample p = torque_command(0, 10, "mpc"), b = torque_command(0, 13, "mpc-b");  // 3 N m apart: agreeing (agree_nm 5)
  p.writer = 1, b.writer = 2;
  p.writer_rank = b.writer_rank = 2;
  double t = 1.0;
  for (std::uint64_t k = 0; k < 6; ++k, t += 0.001) {
    p.sensor_seq = b.sensor_seq = k;
    a.offer(p, k, t);
    a.offer(b, k, t + 0.0001);
    a.tick(k, 0, t + 0.0009, kVelocity);
  }
  // The primary stops at sample 5; over the gap the state moved: the standby answers 8 with 20 N m.
  b.sensor_seq = 8;
  b.torque = JointVector::Constant(20);
  a.offer(b, 8, t);
  const TickDecision d = a.tick(8, 0, t + 0.0009, kVelocity);
  ASSERT_TRUE(d.source_switch);
  EXPECT_DOUBLE_EQ(d.switch_jump, 10.0);       // 10 -> 20 N m
  EXPECT_DOUBLE_EQ(d.switch_divergence, 3.0);  // of which the lanes' own difference at sample 5
  EXPECT_DOUBLE_EQ(a.counters().max_switch_divergence, 3.0);
}

TEST(CommandArbiter, GarbageOrDampingFromTheOwnerHandsOverToAProvenStandby) {
  ArbiterConfig cfg;
  cfg.ownership.rejoin_samples = 2;
  CommandArbiter a(cfg);
  JointCommandSample p = torque_command(0, 10, "mpc"), b = torque_command(0, 10, "mpc-b");
  p.writer = 1, b.writer = 2;
  p.writer_rank = b.writer_rank = 2;
  for (std::uint64_t k = 0; k < 3; ++k) {
    p.sensor_seq = b.sensor_seq = k;
    a.offer(p, k, 0.001 * k);
    a.offer(b, k, 0.001 * k);
    a.tick(k, 0, 0.001 * k + 0.0005, kVelocity);
  }
  JointCommandSample nan = p;
  nan.sensor_seq = 3;
  nan.torque(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.offer(nan, 3, 0.003).refusal, Refusal::NonFinite);
  b.sensor_seq = 3;
  a.offer(b, 3, 0.0031);
  TickDecision d = a.tick(3, 0, 0.0035, kVelocity);
  EXPECT_TRUE(d.source_switch);
  EXPECT_EQ(d.switch_cause, LostRole::Garbage);
  EXPECT_EQ(d.sender, "mpc-b");
  EXPECT_EQ(d.switch_proven_answers, 1u);  // 4 good, 3 agreeing, rejoin 2
  // The new owner answers with damping (its inputs went bad); the old one is good again but
  // has not yet proven itself: the damping command stands.
  JointCommandSample damp = b;
  damp.sensor_seq = 4;
  damp.mode = CommandMode::Damping;
  p.sensor_seq = 4;
  a.offer(p, 4, 0.004);
  a.offer(damp, 4, 0.004);
  d = a.tick(4, 0, 0.0045, kVelocity);
  EXPECT_FALSE(d.source_switch);
  EXPECT_EQ(d.torque, -10 * kVelocity);
  // One more good answer in a row: the old primary takes over from the degraded owner.
  p.sensor_seq = damp.sensor_seq = 5;
  a.offer(p, 5, 0.005);
  a.offer(damp, 5, 0.005);
  d = a.tick(5, 0, 0.0055, kVelocity);
  EXPECT_TRUE(d.source_switch);
  EXPECT_EQ(d.switch_cause, LostRole::Degraded);
  EXPECT_EQ(d.sender, "mpc");
  EXPECT_EQ(d.torque, JointVector::Constant(10));
}

TEST(CommandArbiter, AwaitsTheNewStancesAnswerOnlyWhenNoWriterHasGivenIt) {
  CommandArbiter a(ArbiterConfig{});
  EXPECT_FALSE(a.awaiting_stance_answer(100, 100));  // no command yet: nothing to wait for
  JointCommandSample p = torque_command(99, 10, "mpc"), b = torque_command(99, 10, "mpc-b");
  p.writer = 1, b.writer = 2;
  a.offer(p, 99, 0.0);
  a.offer(b, 99, 0.0);
  a.tick(99, 0, 0.0005, kVelocity);
  EXPECT_FALSE(a.awaiting_stance_answer(99, 0));    // no impact
  EXPECT_TRUE(a.awaiting_stance_answer(100, 100));  // impact: 100 is the new stance's first, unanswered
  b.sensor_seq = 100;
  b.mode = CommandMode::Damping;  // a damping answer is no answer
  a.offer(b, 100, 0.0011);
  EXPECT_TRUE(a.awaiting_stance_answer(100, 100));
  b.mode = CommandMode::Torque;
  a.offer(b, 100, 0.0012);  // the standby's will do
  EXPECT_FALSE(a.awaiting_stance_answer(100, 100));
}

TEST(CommandArbiter, AStandbyForTheNewStanceSparesTheStanceSwitchDamping) {
  ArbiterConfig cfg;
  cfg.ownership.rejoin_samples = 1;
  CommandArbiter a(cfg);
  JointCommandSample p = torque_command(99, 10, "mpc"), b = torque_command(99, 10, "mpc-b");
  p.writer = 1, b.writer = 2;
  a.offer(p, 99, 0.0);
  a.offer(b, 99, 0.0);
  EXPECT_EQ(a.tick(99, 0, 0.0005, kVelocity).sender, "mpc");
  b.sensor_seq = 100;  // impact: 100 is the new stance's first; only the standby answered it
  a.offer(b, 100, 0.001);
  const TickDecision d = a.tick(100, 100, 0.0015, kVelocity);
  EXPECT_EQ(d.source, TickSource::Command);
  EXPECT_TRUE(d.source_switch);
  EXPECT_EQ(d.switch_cause, LostRole::Late);
  EXPECT_EQ(a.counters().stance_ticks, 0u);
}

TEST(CommandArbiter, LockstepPairsTheAnswerToTheCurrentSample) {
  CommandArbiter a(ArbiterConfig{});
  CommandVerdict v;
  EXPECT_EQ(a.pair(torque_command(9), 10, 0, &v), CommandArbiter::Pairing::Old);
  EXPECT_EQ(a.pair(torque_command(11), 10, 0, &v), CommandArbiter::Pairing::Future);
  EXPECT_EQ(v.refusal, Refusal::Future);
  JointCommandSample bad = torque_command(10);
  bad.torque(0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(a.pair(bad, 10, 0, &v), CommandArbiter::Pairing::Invalid);
  EXPECT_EQ(v.refusal, Refusal::NonFinite);
  EXPECT_EQ(a.pair(torque_command(10, 7), 10, 0, &v), CommandArbiter::Pairing::Answer);
  EXPECT_TRUE(v.accepted);
  EXPECT_EQ(a.counters().accepted, 1u);
  EXPECT_EQ(a.counters().refused, 2u);  // the future and the invalid one; the old answer is not a refusal
  EXPECT_EQ(a.counters().lockstep_old, 1u);
}

TEST(CommandArbiter, ResetForgetsTheCommand) {
  CommandArbiter a(ArbiterConfig{});
  a.offer(torque_command(1), 1, 0);
  a.reset();
  EXPECT_EQ(a.tick(1, 0, 0, kVelocity).source, TickSource::Hold);
}

TEST(CommandArbiter, RejectsABadConfig) {
  ArbiterConfig c;
  c.max_damping_gain = 1;  // below the plant's own damping gain
  EXPECT_THROW(CommandArbiter{c}, std::invalid_argument);
}

TEST(CommandArbiter, RefusesAWriterOutOfRangeAndIgnoresTheStandby) {
  ArbiterConfig cfg;
  cfg.ownership.min_rank = 1;
  cfg.ownership.rejoin_samples = 1;
  cfg.agree_nm = 10;  // the standby's 20 N m against the primary's 10: in agreement here
  CommandArbiter a(cfg);
  JointCommandSample primary = torque_command(0, 10, "mpc"), standby = torque_command(0, 20, "mpc-standby"),
                     rogue = torque_command(0, 150, "rogue");
  primary.writer = 1, primary.writer_rank = 2;
  standby.writer = 2, standby.writer_rank = 1;
  rogue.writer = 3, rogue.writer_rank = 1000;
  EXPECT_TRUE(a.offer(primary, 0, 0.0).accepted);
  const CommandVerdict s = a.offer(standby, 0, 0.0001);
  EXPECT_FALSE(s.accepted);
  EXPECT_TRUE(s.standby);
  EXPECT_EQ(s.refusal, Refusal::None);
  const CommandVerdict r = a.offer(rogue, 0, 0.0002);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.refusal, Refusal::Unranked);
  EXPECT_NE(r.reason.find("1000"), std::string::npos);
  EXPECT_EQ(a.tick(0, 0, 0.0005, kVelocity).torque, JointVector::Constant(10));  // the primary's
  EXPECT_EQ(a.counters().refused_unranked, 1u);
  EXPECT_EQ(a.counters().standby, 1u);
  EXPECT_EQ(a.counters().source_switches, 0u);
  // Lockstep: the rogue's answer is refused and skipped, the standby's skipped, the owner's used.
  EXPECT_EQ(a.pair(rogue, 0, 0.001), CommandArbiter::Pairing::Refused);
  EXPECT_EQ(a.pair(standby, 0, 0.001), CommandArbiter::Pairing::Standby);
  EXPECT_EQ(a.pair(primary, 0, 0.001), CommandArbiter::Pairing::Answer);
  // The primary misses the sample the plant waits for: at the resend the standby's answer
  // to it steps the plant, and the standby owns the joints from then on.
  standby.sensor_seq = 1;
  EXPECT_EQ(a.pair(standby, 1, 0.002), CommandArbiter::Pairing::Standby);
  TickDecision d;
  const auto takeover = a.lockstep_takeover(1, 0, 0.052, &d);
  ASSERT_TRUE(takeover);
  EXPECT_EQ(takeover->sender, "mpc-standby");
  EXPECT_TRUE(d.source_switch);
  EXPECT_EQ(a.counters().source_switches, 1u);
  EXPECT_EQ(a.counters().lockstep_takeovers, 1u);
  primary.sensor_seq = standby.sensor_seq = 2;
  EXPECT_EQ(a.pair(primary, 2, 0.053), CommandArbiter::Pairing::Standby);  // back: a standby
  EXPECT_EQ(a.pair(standby, 2, 0.053), CommandArbiter::Pairing::Answer);
  EXPECT_FALSE(a.lockstep_takeover(3, 0, 0.1));  // nobody answered 3: wait
  EXPECT_EQ(a.counters().source_switches, 1u);
}

TEST(CommandArbiter, ALostStandbyIsALossOfRedundancyAndItsReturnTheRepair) {
  ArbiterConfig cfg;
  cfg.ownership.rejoin_samples = 3;
  CommandArbiter a(cfg);
  JointCommandSample p = torque_command(0, 10, "mpc"), b = torque_command(0, 10, "mpc-b");
  p.writer = 1, b.writer = 2;
  p.writer_rank = b.writer_rank = 2;
  double t = 1.0;
  std::uint64_t k = 0;
  auto tick = [&](bool standby_answers) {
    p.sensor_seq = b.sensor_seq = k;
    a.offer(p, k, t);
    if (standby_answers) a.offer(b, k, t + 0.0001);
    const TickDecision d = a.tick(k, 0, t + 0.0009, kVelocity);
    ++k, t += 0.001;
    return d;
  };
  for (int i = 0; i < 2; ++i) EXPECT_EQ(tick(true).ready_standbys, 0u) << "not proven yet";
  TickDecision d = tick(true);
  EXPECT_EQ(d.ready_standbys, 1u);
  EXPECT_FALSE(d.redundancy_restored) << "the first standby is no repair";
  // The standby stops answering: still ready while within the command timeout (20 samples).
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(tick(false).redundancy_lost) << i;
  d = tick(false);
  EXPECT_TRUE(d.redundancy_lost);
  EXPECT_EQ(d.ready_standbys, 0u);
  EXPECT_FALSE(tick(false).redundancy_lost) << "one loss, one flag";
  // It comes back: ready again after rejoin_samples good, agreeing answers.
  EXPECT_FALSE(tick(true).redundancy_restored);
  EXPECT_FALSE(tick(true).redundancy_restored);
  d = tick(true);
  EXPECT_TRUE(d.redundancy_restored);
  EXPECT_EQ(a.counters().redundancy_losses, 1u);
  EXPECT_EQ(a.counters().unprotected_ticks, 4u);  // samples 23..26: none ready
  EXPECT_EQ(a.counters().source_switches, 0u) << "the owner never failed";
}

TEST(CommandArbiter, AWalkWithoutAStandbyNeverLosesRedundancy) {
  CommandArbiter a(ArbiterConfig{});
  for (std::uint64_t k = 0; k < 50; ++k) {
    a.offer(torque_command(k), k, 0.001 * k);
    EXPECT_FALSE(a.tick(k, 0, 0.001 * k + 0.0009, kVelocity).redundancy_lost);
  }
  EXPECT_EQ(a.counters().unprotected_ticks, 0u);
}

TEST(CommandArbiter, AtAnImpactAProvenButDisagreeingStandbyBridgesInsteadOfDamping) {
  ArbiterConfig cfg;
  cfg.ownership.rejoin_samples = 3;
  CommandArbiter a(cfg);
  JointCommandSample p = torque_command(0, 10, "mpc"), b = torque_command(0, 30, "mpc-b");  // 20 N m apart: never agreeing
  p.writer = 1, b.writer = 2;
  p.writer_rank = b.writer_rank = 2;
  double t = 1.0;
  std::uint64_t k = 0;
  for (; k < 5; ++k, t += 0.001) {
    p.sensor_seq = b.sensor_seq = k;
    a.offer(p, k, t);
    a.offer(b, k, t + 0.0001);
    EXPECT_EQ(a.tick(k, 0, t + 0.0009, kVelocity).ready_standbys, 0u) << "it disagrees: not ready";
  }
  // The impact at sample 5: the standby answers the new stance, the owner not yet.
  b.sensor_seq = 5;
  a.offer(b, 5, t);
  TickDecision d = a.tick(5, 5, t + 0.0009, kVelocity);
  EXPECT_EQ(d.source, TickSource::Command);
  EXPECT_TRUE(d.stance_bridged);
  EXPECT_TRUE(d.entered_bridge);
  EXPECT_EQ(d.torque, JointVector::Constant(30)) << "the standby's answer for the new stance";
  EXPECT_EQ(d.sender, "mpc") << "the owner keeps its role";
  EXPECT_FALSE(d.source_switch);
  EXPECT_EQ(a.counters().stance_ticks, 0u);
  EXPECT_EQ(a.counters().stance_bridge_ticks, 1u);
  // The owner answers the new stance: its command again.
  p.sensor_seq = 6;
  a.offer(p, 6, t + 0.001);
  d = a.tick(6, 5, t + 0.0019, kVelocity);
  EXPECT_FALSE(d.stance_bridged);
  EXPECT_EQ(d.torque, JointVector::Constant(10));
}

TEST(CommandArbiter, AtAnImpactAnUnprovenStandbyIsNoBridge) {
  ArbiterConfig cfg;
  cfg.ownership.rejoin_samples = 20;
  CommandArbiter a(cfg);
  JointCommandSample p = torque_command(0, 10, "mpc"), b = torque_command(0, 30, "mpc-b");
  p.writer = 1, b.writer = 2;
  p.writer_rank = b.writer_rank = 2;
  for (std::uint64_t k = 0; k < 5; ++k) {
    p.sensor_seq = k;
    a.offer(p, k, 0.001 * k);
    a.tick(k, 0, 0.001 * k + 0.0009, kVelocity);
  }
  b.sensor_seq = 5;  // a just-started standby: one good answer
  a.offer(b, 5, 0.005);
  const TickDecision d = a.tick(5, 5, 0.0059, kVelocity);
  EXPECT_EQ(d.source, TickSource::StanceSwitch);
  EXPECT_FALSE(d.stance_bridged);
  EXPECT_EQ(a.counters().stance_ticks, 1u);
}

TEST(CommandArbiter, LockstepAStandbyAnsweringAfterTheOwnerProvesItselfAndTakesOverAtTheResend) {
  ArbiterConfig cfg;
  cfg.ownership.rejoin_samples = 20;
  CommandArbiter a(cfg);
  JointCommandSample p = torque_command(0, 10, "mpc"), b = torque_command(0, 10, "mpc-b");
  p.writer = 1, b.writer = 2;
  p.writer_rank = b.writer_rank = 2;
  std::uint64_t k = 0;
  for (; k < 30; ++k) {  // the owner's answer steps sample k; the standby's arrives once k + 1 is published
    p.sensor_seq = b.sensor_seq = k;
    EXPECT_EQ(a.pair(p, k, 0.01 * k), CommandArbiter::Pairing::Answer);
    EXPECT_EQ(a.pair(b, k + 1, 0.01 * k + 0.001), CommandArbiter::Pairing::Standby);
  }
  // The owner is gone: at the resend of sample 30 the standby's answer to it steps the plant.
  b.sensor_seq = 30;
  EXPECT_EQ(a.pair(b, 30, 0.31), CommandArbiter::Pairing::Standby);
  TickDecision d;
  const auto c = a.lockstep_takeover(30, 0, 0.35, &d);
  ASSERT_TRUE(c) << "30 good, agreeing answers of the standby, kept though they came after the owner's";
  EXPECT_EQ(c->sender, "mpc-b");
  EXPECT_TRUE(d.source_switch);
  EXPECT_EQ(a.counters().lockstep_takeovers, 1u);
}
