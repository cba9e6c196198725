// When the plant starts its command relay again and calls it hung, case by case
// (common/plant/include/pivot/plant/relay_keeper.hpp).
#include <gtest/gtest.h>

#include "pivot/plant/relay_keeper.hpp"

using namespace pivot;
using Action = RelayKeeper::Action;

TEST(RelayKeeper, ARelayThatBeatsIsLeftAloneAndBringsItsLane) {
  RelayKeeper k;
  EXPECT_EQ(k.decide(0.0, false, 0), Action::Start) << "none yet: start one";
  k.started(0.0);
  EXPECT_FALSE(k.bringing()) << "no beat yet";
  EXPECT_EQ(k.decide(1.0, true, 0), Action::None) << "within its start-up time";
  EXPECT_EQ(k.decide(1.1, true, 1.09), Action::None);
  EXPECT_TRUE(k.bringing());
  EXPECT_EQ(k.decide(100.0, true, 99.98), Action::None);
  EXPECT_EQ(k.hangs(), 0u);
}

TEST(RelayKeeper, ARelayThatRanLongIsStartedAgainAtOnceOneThatFailedAtStartAfterTheDelay) {
  RelayKeeperConfig c;
  c.restart_s = 1.0;
  RelayKeeper k(c);
  k.started(0.0);
  EXPECT_EQ(k.decide(0.5, true, 0.49), Action::None);
  k.ended(2.0);
  EXPECT_FALSE(k.bringing());
  EXPECT_EQ(k.decide(2.0, false, 0.49), Action::Start) << "it ran 2 s: its lane is unheard until a new one is up";
  k.started(2.0);
  k.ended(2.3);  // failed 0.3 s after its start
  EXPECT_EQ(k.decide(2.5, false, 0.49), Action::None) << "not in a loop";
  EXPECT_EQ(k.decide(3.3, false, 0.49), Action::Start);
  k.started(3.3);
  EXPECT_EQ(k.ends(), 2u);
  EXPECT_EQ(k.decide(3.1, true, 0.49), Action::None) << "the old relay's beat is none of the new one's, but it has its start-up time";
  EXPECT_FALSE(k.bringing());
}

TEST(RelayKeeper, ARelayWhoseBeatIsOlderThanHungIsKilledOnceAndRestartedAfterItsEnd) {
  RelayKeeperConfig c;
  c.hung_s = 0.25;
  c.restart_s = 1.0;
  RelayKeeper k(c);
  k.started(0.0);
  EXPECT_EQ(k.decide(5.0, true, 4.9), Action::None) << "0.1 s: a short stall";
  EXPECT_EQ(k.decide(5.1, true, 4.9), Action::None) << "0.2 s: still within hung_s";
  EXPECT_EQ(k.decide(5.2, true, 4.9), Action::Kill) << "0.3 s: SIGSTOP, or its core taken";
  EXPECT_FALSE(k.bringing());
  EXPECT_EQ(k.decide(5.4, true, 4.9), Action::None) << "killed once, not yet reaped";
  k.ended(5.45);
  EXPECT_EQ(k.decide(5.45, false, 4.9), Action::Start) << "it had run 5 s";
  EXPECT_EQ(k.hangs(), 1u);
  EXPECT_EQ(k.ends(), 1u);
}

TEST(RelayKeeper, ARelayThatNeverBeatsIsHungAfterItsStartUpTime) {
  RelayKeeperConfig c;
  c.startup_s = 3.0;
  RelayKeeper k(c);
  k.started(10.0);
  EXPECT_EQ(k.decide(12.9, true, 0), Action::None);
  EXPECT_EQ(k.decide(13.1, true, 0), Action::Kill);
}

TEST(RelayKeeper, AnEndSeenOnlyAsNotRunningIsCountedOnce) {
  RelayKeeper k;
  k.started(0.0);
  EXPECT_EQ(k.decide(0.5, false, 0.4), Action::None) << "ended now, 0.5 s after its start: restart_s from now";
  k.ended(0.5);  // reaped too: not counted again
  EXPECT_EQ(k.ends(), 1u);
  EXPECT_EQ(k.decide(1.5, false, 0.4), Action::Start);
}
