// The MPC's pairing of a RobotState with its GaitReference, case by case
// (common/controller/include/pivot/controller/state_reference_join.hpp).
#include <gtest/gtest.h>

#include <string>

#include "pivot/controller/state_reference_join.hpp"

using pivot::ReferencePairing;
using pivot::StateReferenceJoin;
using Join = StateReferenceJoin<std::string, int>;

TEST(StateReferenceJoin, NothingBeforeTheFirstStateAndReferencesWait) {
  Join j(0.5);
  EXPECT_FALSE(j.next(0.0));
  j.add_reference(7, 70);  // the planner was faster than our own RobotState delivery
  EXPECT_FALSE(j.next(0.1));
  EXPECT_EQ(j.pending_references(), 1u);
  ASSERT_TRUE(j.add_state(7, "s7", 0.2));
  const auto p = j.next(0.2);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->seq, 7u);
  EXPECT_EQ(p->state, "s7");
  ASSERT_TRUE(p->reference);
  EXPECT_EQ(*p->reference, 70);
  EXPECT_EQ(j.pending_references(), 0u);
}

TEST(StateReferenceJoin, StateWaitsForItsReference) {
  Join j(0.5);
  j.add_state(1, "s1", 0.0);
  EXPECT_FALSE(j.next(0.1));  // no reference yet, not overdue
  j.add_reference(1, 10);
  const auto p = j.next(0.11);
  ASSERT_TRUE(p && p->reference);
  EXPECT_EQ(*p->reference, 10);
  EXPECT_EQ(j.counters().answered, 1u);
  EXPECT_EQ(j.counters().timed_out, 0u);
}

TEST(StateReferenceJoin, MissingReferenceIsAnsweredWithoutOneAfterTheTimeout) {
  Join j(0.5);
  j.add_state(1, "s1", 0.0);
  EXPECT_FALSE(j.next(0.49));
  const auto p = j.next(0.51);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->seq, 1u);
  EXPECT_FALSE(p->reference);  // the caller damps
  EXPECT_EQ(j.counters().timed_out, 1u);
  j.add_reference(1, 10);  // arrives late: its state was answered, dropped
  EXPECT_EQ(j.pending_references(), 0u);
}

TEST(StateReferenceJoin, OnlyTheNewestAnswerableStateIsAnsweredOlderOnesAreSuperseded) {
  Join j(0.5);
  for (std::uint64_t s = 1; s <= 4; ++s) j.add_state(s, std::to_string(s), 0.0);
  j.add_reference(2, 20);
  j.add_reference(3, 30);
  const auto p = j.next(0.01);
  ASSERT_TRUE(p && p->reference);
  EXPECT_EQ(p->seq, 3u);  // 1 and 2 dropped, 4 still waits for its reference
  EXPECT_EQ(j.counters().superseded, 2u);
  EXPECT_EQ(j.pending_states(), 1u);
  EXPECT_FALSE(j.next(0.02));
  j.add_reference(4, 40);
  EXPECT_EQ(j.next(0.03)->seq, 4u);
}

TEST(StateReferenceJoin, StateAtOrBelowTheLastAnsweredIsStale) {
  Join j(0.5);
  j.add_state(5, "s5", 0.0);
  j.add_reference(5, 50);
  ASSERT_TRUE(j.next(0.0));
  EXPECT_FALSE(j.add_state(5, "again", 0.1));
  EXPECT_FALSE(j.add_state(3, "old", 0.1));
  EXPECT_EQ(j.counters().stale_states, 2u);
  EXPECT_TRUE(j.add_state(6, "s6", 0.1));
}

TEST(StateReferenceJoin, MarkAnsweredDropsOlderPendingStatesAndReferences) {
  Join j(0.5);
  j.add_state(1, "s1", 0.0);
  j.add_reference(1, 10);
  j.add_reference(2, 20);
  j.mark_answered(2);  // sample 2 was invalid and damped at once
  EXPECT_EQ(j.pending_states(), 0u);
  EXPECT_EQ(j.pending_references(), 0u);
  EXPECT_EQ(j.counters().superseded, 1u);
  EXPECT_FALSE(j.add_state(2, "s2", 0.1));
}

TEST(StateReferenceJoin, ReferencesAreBounded) {
  Join j(0.5, ReferencePairing::SameSample, 4);
  for (std::uint64_t s = 1; s <= 10; ++s) j.add_reference(s, static_cast<int>(s));
  EXPECT_EQ(j.pending_references(), 4u);
  EXPECT_EQ(j.counters().dropped_references, 6u);
  j.add_state(10, "s10", 0.0);
  EXPECT_EQ(*j.next(0.0)->reference, 10);
}

// PreviousSample pairing: the planner off the critical path.
TEST(StateReferenceJoin, PreviousSampleAnswersAStateWithTheReferenceOfTheSampleBefore) {
  Join j(0.5, ReferencePairing::PreviousSample);
  j.add_state(1, "s1", 0.0, 0);  // the first state of step 0 needs its own reference
  EXPECT_FALSE(j.next(0.0));
  j.add_reference(1, 1);
  auto p = j.next(0.0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->reference_seq, 1u);
  EXPECT_EQ(*p->reference, 1);
  j.add_state(2, "s2", 0.001, 0);  // continues step 0: the reference of sample 1, already here
  p = j.next(0.001);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->seq, 2u);
  EXPECT_EQ(p->reference_seq, 1u);
  EXPECT_EQ(*p->reference, 1);
  j.add_reference(2, 2);  // arrives after its sample was answered: still useful for sample 3
  j.add_state(3, "s3", 0.002, 0);
  p = j.next(0.002);
  ASSERT_TRUE(p);
  EXPECT_EQ(*p->reference, 2);
}

TEST(StateReferenceJoin, PreviousSampleWaitsForItsOwnReferenceAtTheFirstTickOfAStep) {
  Join j(0.5, ReferencePairing::PreviousSample);
  j.add_state(1, "s1", 0.0, 0);
  j.add_reference(1, 1);
  ASSERT_TRUE(j.next(0.0));
  j.add_state(2, "s2", 0.001, 1);  // impact: step 1 starts; the plan of step 0 must not be used
  EXPECT_FALSE(j.next(0.001));
  j.add_reference(2, 2);
  const auto p = j.next(0.001);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->reference_seq, 2u);
}

TEST(StateReferenceJoin, PreviousSampleAfterAGapWaitsForItsOwnReference) {
  Join j(0.5, ReferencePairing::PreviousSample);
  j.add_state(1, "s1", 0.0, 0);
  j.add_reference(1, 1);
  ASSERT_TRUE(j.next(0.0));
  j.add_reference(2, 2);
  j.add_state(3, "s3", 0.002, 0);  // sample 2's state never came: the reference of 2 is not for the state before
  EXPECT_FALSE(j.next(0.002));
  j.add_reference(3, 3);
  EXPECT_EQ(j.next(0.002)->reference_seq, 3u);
}

TEST(StateReferenceJoin, PreviousSampleWaitsForAReferenceStillOnItsWay) {
  // Lockstep determinism: the needed reference is fixed when the state arrives; a state is
  // never answered with an older or newer one because of arrival order.
  Join j(0.5, ReferencePairing::PreviousSample);
  j.add_state(1, "s1", 0.0, 0);
  j.add_reference(1, 1);
  ASSERT_TRUE(j.next(0.0));
  j.add_state(2, "s2", 0.001, 0);
  ASSERT_TRUE(j.next(0.001));      // with reference 1
  j.add_state(3, "s3", 0.002, 0);  // needs reference 2, not here yet
  EXPECT_FALSE(j.next(0.002));
  j.add_reference(3, 3);
  EXPECT_FALSE(j.next(0.002));
  j.add_reference(2, 2);
  EXPECT_EQ(*j.next(0.002)->reference, 2);
  EXPECT_FALSE(j.next(0.7));  // nothing pending
}

// StepStart pairing: the earliest reference of the state's own step; the MPC evaluates the
// plan of its own sample from it.
TEST(StateReferenceJoin, StepStartAnswersEveryStateOfAStepWithTheStepsFirstReference) {
  Join j(0.5, ReferencePairing::StepStart);
  j.add_state(10, "s10", 0.0, 3);  // the first state of step 3 waits for its own reference
  EXPECT_FALSE(j.next(0.0));
  j.add_reference(10, 10, 3);
  auto p = j.next(0.0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->reference_seq, 10u);
  for (std::uint64_t s = 11; s < 15; ++s) {  // the rest of the step: at once, with reference 10
    j.add_state(s, "s", 0.001 * s, 3);
    p = j.next(0.001 * s);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->seq, s);
    EXPECT_EQ(*p->reference, 10);
    j.add_reference(s, static_cast<int>(s), 3);  // later references of the step are not kept
  }
  EXPECT_EQ(j.pending_references(), 1u);
  EXPECT_EQ(j.counters().dropped_references, 0u);
}

TEST(StateReferenceJoin, StepStartNeverPairsAStateWithAReferenceOfAnOldStepNumbering) {
  // Steps 5 and 6 of the first numbering; the estimator restarts and counts 0, 1, ... again.
  Join j(0.5, ReferencePairing::StepStart);
  j.add_state(100, "s100", 0.0, 5);
  j.add_reference(100, 100, 5);
  ASSERT_TRUE(j.next(0.0));
  j.add_reference(101, 101, 6);      // the planner's reference of the next step arrives early
  j.add_state(200, "s200", 1.0, 0);  // the restarted numbering: step 0
  j.add_reference(200, 200, 0);
  auto p = j.next(1.0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->reference_seq, 200u);
  for (std::uint64_t s = 201; s < 206; ++s) {  // steps 1..5 of the new numbering
    const std::uint32_t step = static_cast<std::uint32_t>(s - 200);
    j.add_state(s, "s", 1.0, step);
    j.add_reference(s, static_cast<int>(s), step);
    p = j.next(1.0);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->reference_seq, s);
  }
  j.add_state(206, "s206", 1.0, 6);  // step 6 again: never with reference 101 of the old step 6
  p = j.next(1.0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->reference_seq, 205u);  // the newest, of step 5: its parameters
  EXPECT_FALSE(p->own_step);
  j.add_reference(206, 206, 6);
  j.add_state(207, "s207", 1.0, 6);
  p = j.next(1.0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->reference_seq, 206u);
  EXPECT_TRUE(p->own_step);
}

TEST(StateReferenceJoin, StepStartAnswersANewStepsFirstStateAtOnceWithTheParametersOfThePreviousStep) {
  Join j(0.5, ReferencePairing::StepStart);
  j.add_state(1, "s1", 0.0, 0);
  j.add_reference(1, 1, 0);
  ASSERT_TRUE(j.next(0.0));
  j.add_state(2, "s2", 0.001, 1);  // impact: the planner is still at work on step 1's reference
  auto p = j.next(0.001);
  ASSERT_TRUE(p);  // at once: the caller takes the step start from this state, the parameters from step 0's
  EXPECT_EQ(p->reference_seq, 1u);
  EXPECT_FALSE(p->own_step);
  j.add_reference(2, 2, 1);  // step 1's own, computed from sample 2
  j.add_state(3, "s3", 0.002, 1);
  p = j.next(0.002);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->reference_seq, 2u);
  EXPECT_TRUE(p->own_step);
  EXPECT_EQ(j.pending_references(), 1u);  // step 0's reference dropped
}

TEST(StateReferenceJoin, StepStartFallsBackToALaterReferenceOfTheStepIfTheFirstIsLost) {
  Join j(0.5, ReferencePairing::StepStart);
  j.add_state(5, "s5", 0.0, 2);
  j.add_reference(6, 6, 2);  // the reference of sample 5 never came; 6's is not for an earlier sample
  EXPECT_FALSE(j.next(0.0));
  j.add_state(6, "s6", 0.001, 2);
  const auto p = j.next(0.001);  // 6 answered with its own; 5 superseded
  ASSERT_TRUE(p);
  EXPECT_EQ(p->seq, 6u);
  EXPECT_EQ(p->reference_seq, 6u);
  EXPECT_EQ(j.counters().superseded, 1u);
  j.add_state(7, "s7", 0.002, 2);
  EXPECT_EQ(j.next(0.002)->reference_seq, 6u);
}
