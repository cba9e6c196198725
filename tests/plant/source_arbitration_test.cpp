// Which redundant source is in charge, case by case (common/plant/include/pivot/plant/source_arbitration.hpp).
#include <gtest/gtest.h>

#include "pivot/plant/source_arbitration.hpp"

using namespace pivot;

namespace {

using Arbitration = SourceArbitration<int>;
using Role = Arbitration::Role;

ArbitrationConfig config(std::uint64_t rejoin = 2, std::uint64_t late = 0) {
  ArbitrationConfig c;
  c.min_rank = 1;
  c.max_rank = 100;
  c.rejoin_samples = rejoin;
  c.late_samples = late;
  c.return_samples = 0;  // the return of a higher rank early in a stance: its own tests
  return c;
}

// Sources a and b answer samples from..to (inclusive), good answers.
void both(Arbitration& x, std::uint64_t from, std::uint64_t to, std::int32_t sa = 10, std::int32_t sb = 10) {
  for (std::uint64_t k = from; k <= to; ++k) {
    x.answer(1, sa, k, static_cast<int>(k), false, 0.001 * k);
    x.answer(2, sb, k, static_cast<int>(k), false, 0.001 * k + 0.0001);
    x.agree(1, true);  // the caller compared the two answers to k: equal
    x.agree(2, true);
    x.decide(k, 0, 0.001 * k + 0.0009);
  }
}

}  // namespace

TEST(SourceArbitration, ASourceOutOfRangeIsNeverStoredNorInCharge) {
  Arbitration x(config());
  EXPECT_EQ(x.answer(66, 1000, 0, 0, false, 0), Role::Unranked);
  EXPECT_EQ(x.answer(67, 0, 0, 0, false, 0), Role::Unranked);
  EXPECT_EQ(x.garbage(68, 101, 0), Role::Unranked);
  EXPECT_TRUE(x.sources().empty());
  EXPECT_FALSE(x.decide(0, 0, 0).owner);
}

TEST(SourceArbitration, TheFirstGoodAnswerOwnsAndAStrongerLaterOneIsAStandby) {
  Arbitration x(config());
  EXPECT_EQ(x.answer(7, 5, 0, 0, /*degraded*/ true, 0), Role::Standby);  // a fallback never takes the role
  EXPECT_EQ(x.answer(7, 5, 1, 0, false, 0.001), Role::Owner);
  EXPECT_EQ(x.answer(9, 50, 1, 0, false, 0.0011), Role::Standby);
  for (std::uint64_t k = 2; k <= 10; ++k) {
    EXPECT_EQ(x.answer(9, 50, k, 0, false, 0.001 * k), Role::Standby);
    EXPECT_EQ(x.answer(7, 5, k, 0, false, 0.001 * k + 0.0001), Role::Owner);
    EXPECT_FALSE(x.decide(k, 0, 0.001 * k + 0.0005).switched);
  }
}

TEST(SourceArbitration, WithOnlyFallbackAnswersTheStrongestSourceIsObeyed) {
  Arbitration x(config(/*rejoin*/ 2));
  x.answer(1, 5, 0, 0, true, 0);
  x.answer(2, 8, 0, 0, true, 0);
  x.garbage(3, 9, 0);
  EXPECT_EQ(x.decide(0, 0, 0).owner, 2u);  // its damping is what the plant gets
  x.agree(1, true), x.agree(1, true);
  x.answer(1, 5, 1, 0, false, 0.001);  // good, but not yet proven
  x.answer(2, 8, 1, 0, true, 0.001);
  EXPECT_FALSE(x.decide(1, 0, 0.0015).switched);
  x.answer(1, 5, 2, 0, false, 0.002);
  x.answer(2, 8, 2, 0, true, 0.002);
  const auto d = x.decide(2, 0, 0.0025);
  EXPECT_TRUE(d.switched);
  EXPECT_EQ(d.why, LostRole::Degraded);
  EXPECT_EQ(d.owner, 1u);
}

TEST(SourceArbitration, ALateOwnerHandsOverToAProvenStandbyAndComesBackAsAStandby) {
  Arbitration x(config(/*rejoin*/ 3));
  both(x, 0, 4);
  ASSERT_EQ(x.owner(), 1u);
  x.answer(2, 10, 5, 5, false, 0.0051);  // 1 is silent from sample 5 on
  const auto d = x.decide(5, 0, 0.0059);
  EXPECT_TRUE(d.switched);
  EXPECT_EQ(d.owner, 2u);
  EXPECT_EQ(d.previous, 1u);
  EXPECT_EQ(d.why, LostRole::Late);
  EXPECT_NEAR(d.since_previous_good_s, 0.0059 - 0.004, 1e-12);
  EXPECT_EQ(d.samples_since_previous_good, 1u) << "its last good answer was to sample 4; 5 is the newest (the plant's time)";
  // 1 comes back on time: a standby, however many good answers it gives.
  both(x, 6, 30);
  EXPECT_EQ(x.owner(), 2u);
  // 2 fails now: 1 has proven itself, it takes over.
  x.answer(1, 10, 31, 31, false, 0.031);
  EXPECT_TRUE(x.decide(31, 0, 0.0319).switched);
  EXPECT_EQ(x.owner(), 1u);
}

TEST(SourceArbitration, AStandbyThatJustFailedMustProveItselfBeforeTakingOver) {
  Arbitration x(config(/*rejoin*/ 3));
  both(x, 0, 4);
  x.garbage(2, 10, 0.0049);               // the standby's answer to 5 was garbage
  x.answer(2, 10, 6, 6, false, 0.006);    // one good answer since
  const auto d = x.decide(6, 0, 0.0065);  // the owner is late, but the standby has 1 of 3 good answers
  EXPECT_FALSE(d.switched);
  EXPECT_EQ(d.owner, 1u);  // none eligible: the owner stays (the caller's watchdog decides)
  x.answer(2, 10, 7, 7, false, 0.007);
  x.answer(2, 10, 8, 8, false, 0.008);
  EXPECT_TRUE(x.decide(8, 0, 0.0085).switched);
  EXPECT_EQ(x.owner(), 2u);
}

TEST(SourceArbitration, GarbageDegradedAndThePreviousStanceEachCostTheRole) {
  {
    Arbitration x(config());
    both(x, 0, 3);
    x.garbage(1, 10, 0.0035);
    x.answer(2, 10, 4, 4, false, 0.004);
    EXPECT_EQ(x.decide(4, 0, 0.0045).why, LostRole::Garbage);
  }
  {
    Arbitration x(config());
    both(x, 0, 3);
    x.answer(1, 10, 4, 4, /*degraded*/ true, 0.004);
    x.answer(2, 10, 4, 4, false, 0.004);
    EXPECT_EQ(x.decide(4, 0, 0.0045).why, LostRole::Degraded);
  }
  {
    Arbitration x(config(/*rejoin*/ 2, /*late*/ 2));
    both(x, 0, 3);
    x.answer(2, 10, 4, 4, false, 0.004);  // the owner answered 3, the stance started at 4
    const auto d = x.decide(4, 4, 0.0045);
    EXPECT_TRUE(d.switched);
    EXPECT_EQ(d.why, LostRole::Stance);
  }
}

TEST(SourceArbitration, LateSamplesToleratesAnOwnerThatFarBehind) {
  Arbitration x(config(/*rejoin*/ 1, /*late*/ 2));
  both(x, 0, 3);
  x.answer(2, 10, 4, 4, false, 0.004);
  x.answer(2, 10, 5, 5, false, 0.005);
  EXPECT_FALSE(x.decide(5, 0, 0.0055).switched);  // the owner answered 3: 2 behind, on time
  x.answer(2, 10, 6, 6, false, 0.006);
  EXPECT_TRUE(x.decide(6, 0, 0.0065).switched);                       // 3 behind
  EXPECT_FALSE(x.decide(6, 0, 0.007, /*late override*/ 0).switched);  // the new owner answered 6
}

TEST(SourceArbitration, TheStrongestThenTheFreshestEligibleStandbyTakesOver) {
  Arbitration x(config(/*rejoin*/ 1));
  x.answer(1, 10, 0, 0, false, 0);
  x.answer(2, 5, 0, 0, false, 0);
  x.answer(3, 8, 0, 0, false, 0);
  for (Arbitration::Id id : {2, 3, 4}) x.agree(id, true);
  x.answer(2, 5, 1, 1, false, 0.001);
  x.answer(3, 8, 1, 1, false, 0.001);
  EXPECT_EQ(x.decide(1, 0, 0.0015).owner, 3u);
  x.answer(2, 5, 2, 2, false, 0.002);
  x.answer(4, 5, 3, 3, false, 0.003);  // equal strength to 2, fresher
  x.agree(4, true);
  EXPECT_EQ(x.decide(3, 0, 0.0035).owner, 4u);
}

TEST(SourceArbitration, ForgettingAnswersKeepsTheOwnerAndMakesStandbysProveThemselvesAgain) {
  Arbitration x(config(/*rejoin*/ 2));
  both(x, 0, 3);
  x.forget_answers();
  EXPECT_FALSE(x.source(1)->has_answer);
  EXPECT_EQ(x.owner(), 1u);
  x.answer(2, 10, 4, 4, false, 0.004);
  EXPECT_FALSE(x.decide(4, 4, 0.0045).switched);  // one good answer of 2: not yet
}

TEST(SourceArbitration, BeyondMaxSourcesTheStalestNonOwnerIsEvicted) {
  ArbitrationConfig c = config();
  c.max_sources = 2;
  Arbitration x(c);
  x.answer(1, 10, 0, 0, false, 0.0);
  x.answer(2, 10, 0, 0, false, 0.1);
  x.answer(3, 10, 0, 0, false, 0.2);
  EXPECT_EQ(x.sources().size(), 2u);
  EXPECT_TRUE(x.source(1));   // the owner stays
  EXPECT_FALSE(x.source(2));  // the stalest other
  EXPECT_TRUE(x.source(3));
  c.rejoin_samples = 0;
  EXPECT_THROW(Arbitration{c}, std::invalid_argument);
}

TEST(SourceArbitration, WhenBothAreLateTheFresherStandbyTakesOver) {
  Arbitration x(config(/*rejoin*/ 2));
  both(x, 0, 4);
  x.answer(2, 10, 6, 6, false, 0.0065);  // the owner answered 4, the standby 6, sample 8 is due
  const auto d = x.decide(8, 0, 0.0085);
  EXPECT_TRUE(d.switched);
  EXPECT_EQ(d.owner, 2u);
  x.answer(1, 10, 5, 5, false, 0.0086);  // the old owner, 3 behind: no switch back to an older answer
  EXPECT_FALSE(x.decide(9, 0, 0.0095).switched);
}

TEST(SourceArbitration, ASwitchCountsTheSamplesEveryProvenStandbyWasAsFarBehindAsTheLateOwner) {
  Arbitration x(config(/*rejoin*/ 2, /*late*/ 2));
  both(x, 0, 10);
  // Both stall after answering 10: the owner is late from sample 13 on, and the standby has
  // nothing newer to hand over at 13..17 (5 samples, each counted once however often decided).
  for (std::uint64_t k = 11; k <= 17; ++k) {
    EXPECT_FALSE(x.decide(k, 0, 0.001 * k).switched);
    EXPECT_FALSE(x.decide(k, 0, 0.001 * k + 0.0005).switched);
  }
  x.answer(2, 10, 16, 16, false, 0.0181);  // the standby resumes first
  const auto d = x.decide(18, 0, 0.0185);
  ASSERT_TRUE(d.switched);
  EXPECT_EQ(d.samples_since_previous_good, 8u);
  EXPECT_EQ(d.samples_standbys_as_late, 5u) << "13..17: late owner, nothing newer from the standby";
  // The count starts anew: the next late owner (2) with a standby (1) fresh at once counts 0.
  both(x, 19, 25);
  x.answer(1, 10, 28, 28, false, 0.0281);
  const auto e = x.decide(28, 0, 0.0285);
  ASSERT_TRUE(e.switched);
  EXPECT_EQ(e.owner, 1u);
  EXPECT_EQ(e.samples_standbys_as_late, 0u);
}

TEST(SourceArbitration, AStandbyStillProvingItselfIsNotCountedAsFarBehind) {
  Arbitration x(config(/*rejoin*/ 3, /*late*/ 0));
  both(x, 0, 1);                                  // 2 good answers in a row each: not yet proven (rejoin is 3)
  EXPECT_FALSE(x.decide(2, 0, 0.0025).switched);  // the owner late, the standby not proven: not counted
  EXPECT_FALSE(x.decide(3, 0, 0.0035).switched);
  both(x, 4, 4);  // both proven now, the owner on time again
  x.answer(2, 10, 5, 5, false, 0.0051);
  const auto d = x.decide(5, 0, 0.0055);
  ASSERT_TRUE(d.switched);
  EXPECT_EQ(d.owner, 2u);
  EXPECT_EQ(d.samples_standbys_as_late, 0u) << "at 2 and 3 the standby was not proven; at 5 it was newer";
}

TEST(SourceArbitration, AStandbyThatDisagreesWithTheOwnerIsNeverHandedTheRole) {
  Arbitration x(config(/*rejoin*/ 2));
  both(x, 0, 4);
  x.agree(2, false);  // its answer to 4 differed from the owner's (another plan, a restarted lane)
  x.answer(2, 10, 5, 5, false, 0.005);
  EXPECT_FALSE(x.decide(5, 0, 0.0055).switched);  // the owner is late, the standby not trusted
  x.agree(2, true);
  x.agree(2, true);
  x.answer(2, 10, 6, 6, false, 0.006);
  EXPECT_TRUE(x.decide(6, 0, 0.0065).switched);
}

TEST(SourceArbitration, AReadyStandbyIsProvenFreshAndNotTheOwner) {
  Arbitration x(config(/*rejoin*/ 3));
  both(x, 0, 1);
  EXPECT_EQ(x.ready_standbys(1, 5), 0u) << "two good answers are not yet rejoin_samples";
  both(x, 2, 4);
  EXPECT_EQ(x.owner(), 1u);
  EXPECT_EQ(x.ready_standbys(4, 5), 1u) << "b: proven and fresh";
  EXPECT_EQ(x.ready_standbys(10, 5), 0u) << "b's newest answer is 6 samples behind";
  x.answer(2, 10, 5, 5, true, 0.005);  // b answers with a fallback
  EXPECT_EQ(x.ready_standbys(5, 5), 0u);
  both(x, 6, 8);
  EXPECT_EQ(x.ready_standbys(8, 5), 1u);
  x.agree(2, false);  // b disagreed with the owner on one sample
  EXPECT_EQ(x.ready_standbys(8, 5), 0u);
  both(x, 9, 11);
  x.garbage(2, 10, 0.012);
  EXPECT_EQ(x.ready_standbys(11, 5), 0u) << "garbage since its newest answer";
}

TEST(SourceArbitration, ASourceBackFromAnAbsenceProvesItselfAgain) {
  ArbitrationConfig c = config(/*rejoin*/ 3);
  c.absent_samples = 5;
  Arbitration x(c);
  both(x, 0, 4);
  ASSERT_EQ(x.owner(), 1u);
  for (std::uint64_t k = 5; k <= 10; ++k) x.answer(1, 10, k, 0, false, 0.001 * k), x.decide(k, 0, 0.001 * k);  // b stopped
  x.answer(2, 10, 11, 0, false, 0.011);  // b resumes: 7 samples after its previous answer
  x.agree(2, true);
  x.answer(1, 10, 11, 0, false, 0.011);
  EXPECT_EQ(x.source(2)->good_streak, 1u);
  EXPECT_EQ(x.ready_standbys(11, 5), 0u);
  x.answer(1, 10, 12, 0, false, 0.012);  // the owner is late at 13: b has not proven itself yet
  EXPECT_FALSE(x.decide(13, 0, 0.0135).switched);
}

TEST(SourceArbitration, ALongSilentStandbyIsForgotten) {
  ArbitrationConfig c = config();
  c.absent_samples = 5;
  c.forget_samples = 10;
  Arbitration x(c);
  both(x, 0, 2);
  ASSERT_EQ(x.sources().size(), 2u);
  for (std::uint64_t k = 3; k <= 13; ++k) x.answer(1, 10, k, 0, false, 0.001 * k), x.decide(k, 0, 0.001 * k);
  EXPECT_EQ(x.sources().size(), 1u) << "b's newest answer (2) is 11 samples behind 13";
  EXPECT_EQ(x.owner(), 1u);
  EXPECT_THROW(SourceArbitration<int>([] {
                 ArbitrationConfig b;
                 b.forget_samples = b.absent_samples;
                 return b;
               }()),
               std::invalid_argument);
}

// The primary drives whenever it is live: a higher-ranked source that came back and proved
// itself takes the role back, but only early in a stance (return_samples after its first
// sample), where both plans start anew; mid-stance it stays a standby.
TEST(SourceArbitration, AHigherRankBackAndProvenTakesTheRoleBackEarlyInTheNextStance) {
  ArbitrationConfig c = config(/*rejoin*/ 3);
  c.return_samples = 5;
  Arbitration x(c);
  // The standby (rank 1) answered first: it owns.
  x.answer(2, 1, 0, 0, false, 0.0001);
  x.decide(0, 0, 0.0009);
  ASSERT_EQ(x.owner(), 2u);
  // The primary (rank 2) answers too, in agreement, from sample 1 on; the stance began at 0.
  both(x, 1, 4, /*sa*/ 2, /*sb*/ 1);
  EXPECT_EQ(x.owner(), 1u) << "within return_samples of the stance's first sample: the primary takes the role back";
  // Mid-stance: the primary fails and comes back; the standby keeps the role until a new stance.
  x.answer(2, 1, 5, 5, false, 0.0051);
  ASSERT_TRUE(x.decide(5, 0, 0.0059).switched);
  ASSERT_EQ(x.owner(), 2u);
  both(x, 6, 99, 2, 1);
  EXPECT_EQ(x.owner(), 2u) << "mid-stance (samples 6..99 of a stance begun at 0): no switch back";
  // A new stance at 100: both answer it; the primary is proven and takes the role back.
  for (std::uint64_t k = 100; k <= 101; ++k) {
    x.answer(2, 1, k, static_cast<int>(k), false, 0.001 * k);
    x.answer(1, 2, k, static_cast<int>(k), false, 0.001 * k + 0.0001);
    x.agree(1, true);
    x.agree(2, true);
    const auto d = x.decide(k, 100, 0.001 * k + 0.0009);
    if (k == 100) {
      EXPECT_TRUE(d.switched);
      EXPECT_EQ(d.why, LostRole::Outranked);
      EXPECT_EQ(d.previous, 2u);
    }
  }
  EXPECT_EQ(x.owner(), 1u);
}

TEST(SourceArbitration, AHigherRankThatDisagreesOrHasNotAnsweredTheNewStanceDoesNotTakeTheRoleBack) {
  ArbitrationConfig c = config(/*rejoin*/ 3);
  c.return_samples = 5;
  Arbitration x(c);
  x.answer(2, 1, 0, 0, false, 0.0001);
  x.decide(0, 0, 0.0009);
  for (std::uint64_t k = 1; k <= 4; ++k) {  // the primary answers, but its answers disagree
    x.answer(2, 1, k, static_cast<int>(k), false, 0.001 * k);
    x.answer(1, 2, k, static_cast<int>(k), false, 0.001 * k + 0.0001);
    x.agree(1, false);
    x.decide(k, 0, 0.001 * k + 0.0009);
  }
  EXPECT_EQ(x.owner(), 2u);
  // A new stance at 10: only the standby has answered it yet.
  for (std::uint64_t k = 5; k <= 9; ++k) both(x, k, k, 2, 1);
  x.answer(2, 1, 10, 10, false, 0.0101);
  EXPECT_FALSE(x.decide(10, 10, 0.0109).switched);
  EXPECT_EQ(x.owner(), 2u);
}
