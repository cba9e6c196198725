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
  return c;
}

const JointVector kVelocity = JointVector::Constant(0.5);

}  // namespace

TEST(CommandArbiter, HoldsUntilTheFirstCommand) {
  CommandArbiter a(ArbiterConfig{});
  EXPECT_EQ(a.tick(0, 0.0, kVelocity).source, TickSource::Hold);
  EXPECT_EQ(a.tick(0, 5.0, kVelocity).source, TickSource::Hold);  // no watchdog before any command
  EXPECT_TRUE(a.offer(torque_command(3), 3, 5.0).accepted);
  const TickDecision d = a.tick(0, 5.0005, kVelocity);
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
  EXPECT_EQ(a.tick(0, 0, kVelocity).source, TickSource::Hold);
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
  CommandArbiter a(ArbiterConfig{});  // 20 ms at 1 ms per sample
  EXPECT_TRUE(a.offer(torque_command(80), 100, 0).accepted);   // 20 ms: at the limit
  EXPECT_EQ(a.offer(torque_command(79), 100, 0).refusal, Refusal::Old);  // 21 ms
  EXPECT_EQ(a.counters().refused_old, 1u);
}

TEST(CommandArbiter, WatchdogDampsWhenCommandsStopAndRecovers) {
  CommandArbiter a(ArbiterConfig{});
  a.offer(torque_command(1), 1, 1.0);
  EXPECT_EQ(a.tick(0, 1.019, kVelocity).source, TickSource::Command);
  const TickDecision d = a.tick(0, 1.0201, kVelocity);
  EXPECT_EQ(d.source, TickSource::Watchdog);
  EXPECT_TRUE(d.entered_fallback);
  EXPECT_EQ(d.torque, -10 * kVelocity);
  EXPECT_FALSE(a.tick(0, 1.03, kVelocity).entered_fallback);  // reported once
  a.offer(torque_command(31), 31, 1.031);
  const TickDecision back = a.tick(0, 1.031, kVelocity);
  EXPECT_EQ(back.source, TickSource::Command);
  EXPECT_TRUE(back.left_fallback);
  EXPECT_EQ(a.counters().watchdog_ticks, 2u);
}

TEST(CommandArbiter, NeverHoldsACommandAcrossTheStanceSwitch) {
  CommandArbiter a(ArbiterConfig{});
  a.offer(torque_command(99), 99, 0.0);
  // Impact: sample 100 is the new stance's first; the newest command answers 99.
  const TickDecision d = a.tick(100, 0.001, kVelocity);
  EXPECT_EQ(d.source, TickSource::StanceSwitch);
  EXPECT_EQ(d.torque, -10 * kVelocity);
  a.offer(torque_command(100, 20), 100, 0.0015);
  EXPECT_EQ(a.tick(100, 0.002, kVelocity).source, TickSource::Command);
  EXPECT_EQ(a.counters().stance_ticks, 1u);
}

TEST(CommandArbiter, DampingCommandsUseTheirGainOrTheDefault) {
  CommandArbiter a(ArbiterConfig{});
  JointCommandSample c = torque_command(1);
  c.mode = CommandMode::Damping;
  c.damping_gain = 3;
  a.offer(c, 1, 0);
  EXPECT_EQ(a.tick(0, 0, kVelocity).torque, -3 * kVelocity);
  c.damping_gain = 0;  // <= 0: the plant's default
  a.offer(c, 1, 0);
  EXPECT_EQ(a.tick(0, 0, kVelocity).torque, -10 * kVelocity);
  c.mode = CommandMode::Zero;
  a.offer(c, 1, 0);
  EXPECT_EQ(a.tick(0, 0, kVelocity).torque, JointVector::Zero());
}

TEST(CommandArbiter, CountsAndTimesAChangeOfSender) {
  CommandArbiter a(ArbiterConfig{});
  a.offer(torque_command(1, 10, "mpc"), 1, 1.0);
  EXPECT_FALSE(a.offer(torque_command(2, 10, "mpc"), 2, 1.001).source_switch);
  const CommandVerdict v = a.offer(torque_command(5, 10, "mpc-standby"), 5, 1.004);
  EXPECT_TRUE(v.source_switch);
  EXPECT_EQ(v.previous_sender, "mpc");
  EXPECT_NEAR(v.switch_gap_s, 0.003, 1e-12);
  EXPECT_EQ(a.counters().source_switches, 1u);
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
  EXPECT_EQ(a.tick(0, 0, kVelocity).source, TickSource::Hold);
}

TEST(CommandArbiter, RejectsABadConfig) {
  ArbiterConfig c;
  c.max_damping_gain = 1;  // below the plant's own damping gain
  EXPECT_THROW(CommandArbiter{c}, std::invalid_argument);
}

TEST(WriterOwnership, TheStrongestLiveWriterInRangeOwnsTheTopic) {
  WriterOwnership o(OwnershipConfig{1, 100, 0.02});
  using R = WriterOwnership::Role;
  EXPECT_EQ(o.offer(/*writer*/ 7, /*strength*/ 5, 0.000), R::Owner);     // alone: the owner
  EXPECT_EQ(o.offer(9, 10, 0.001), R::Owner);                            // stronger: takes over
  EXPECT_EQ(o.offer(7, 5, 0.002), R::Standby);
  EXPECT_EQ(o.offer(66, 1000, 0.003), R::OutOfRange);                    // declares too much: never
  EXPECT_EQ(o.offer(67, 0, 0.003), R::OutOfRange);                       // or too little
  EXPECT_EQ(o.owner(0.003), 9u);
  EXPECT_EQ(o.live_writers(0.003), 2);
  // The owner falls silent: after the lease the standby owns the topic.
  EXPECT_EQ(o.offer(7, 5, 0.015), R::Standby);  // 14 ms after the owner's last sample
  EXPECT_EQ(o.offer(7, 5, 0.022), R::Owner);    // 21 ms
  EXPECT_EQ(o.live_writers(0.022), 1);
  // It comes back: the stronger one owns again.
  EXPECT_EQ(o.offer(9, 10, 0.030), R::Owner);
  EXPECT_EQ(o.offer(7, 5, 0.031), R::Standby);
}

TEST(WriterOwnership, TheCurrentOwnerKeepsATie) {
  WriterOwnership o(OwnershipConfig{1, 100, 0.02});
  using R = WriterOwnership::Role;
  EXPECT_EQ(o.offer(5, 10, 0.0), R::Owner);
  EXPECT_EQ(o.offer(3, 10, 0.001), R::Standby);  // equal strength, lower id: the owner keeps it
  EXPECT_EQ(o.offer(5, 10, 0.002), R::Owner);
  EXPECT_EQ(o.offer(3, 10, 0.030), R::Owner);    // the owner's lease ran out
  EXPECT_EQ(o.offer(5, 10, 0.031), R::Standby);  // and now 3 keeps the tie
  EXPECT_THROW(WriterOwnership(OwnershipConfig{10, 1, 0.02}), std::invalid_argument);
  EXPECT_THROW(WriterOwnership(OwnershipConfig{1, 10, 0}), std::invalid_argument);
}

TEST(CommandArbiter, RefusesAWriterOutOfRangeAndIgnoresTheStandby) {
  ArbiterConfig cfg;
  cfg.ownership = {1, 100, 0.02};
  CommandArbiter a(cfg);
  JointCommandSample primary = torque_command(0, 10, "mpc"), standby = torque_command(0, 20, "mpc-standby"),
                     rogue = torque_command(0, 150, "rogue");
  primary.writer = 1, primary.writer_strength = 10;
  standby.writer = 2, standby.writer_strength = 5;
  rogue.writer = 3, rogue.writer_strength = 1000;
  EXPECT_TRUE(a.offer(primary, 0, 0.0).accepted);
  const CommandVerdict s = a.offer(standby, 0, 0.0001);
  EXPECT_FALSE(s.accepted);
  EXPECT_TRUE(s.standby);
  EXPECT_EQ(s.refusal, Refusal::None);
  const CommandVerdict r = a.offer(rogue, 0, 0.0002);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.refusal, Refusal::Strength);
  EXPECT_NE(r.reason.find("1000"), std::string::npos);
  EXPECT_EQ(a.tick(0, 0.0005, kVelocity).torque, JointVector::Constant(10));  // the primary's
  EXPECT_EQ(a.counters().refused_strength, 1u);
  EXPECT_EQ(a.counters().standby, 1u);
  EXPECT_EQ(a.counters().source_switches, 0u);
  // Lockstep: the rogue's answer is refused and skipped, the standby's skipped, the owner's used.
  EXPECT_EQ(a.pair(rogue, 0, 0.001), CommandArbiter::Pairing::Refused);
  EXPECT_EQ(a.pair(standby, 0, 0.001), CommandArbiter::Pairing::Standby);
  EXPECT_EQ(a.pair(primary, 0, 0.001), CommandArbiter::Pairing::Answer);
  // The primary falls silent for more than the lease: the standby drives, a source switch.
  standby.sensor_seq = 40;
  const CommandVerdict takeover = a.offer(standby, 40, 0.030);
  EXPECT_TRUE(takeover.accepted);
  EXPECT_TRUE(takeover.source_switch);
  EXPECT_EQ(a.counters().source_switches, 1u);
}
