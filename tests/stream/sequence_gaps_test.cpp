// pivot::SequenceGaps, case by case (the behaviour listed in its header).
#include <gtest/gtest.h>

#include "pivot/stream/sequence_gaps.hpp"

namespace pivot {

TEST(SequenceGaps, TheFirstSampleSetsTheOriginNothingBeforeItIsLost) {
  SequenceGaps g;
  g.add(5000);
  EXPECT_EQ(g.lost(), 0u);
  EXPECT_EQ(g.received(), 1u);
}

TEST(SequenceGaps, AJumpOfKLosesKMinusOne) {
  SequenceGaps g;
  for (std::uint64_t s : {10, 11, 12, 15, 16, 20}) g.add(s);
  EXPECT_EQ(g.lost(), 2u + 3u);
  EXPECT_EQ(g.received(), 6u);
}

TEST(SequenceGaps, ARepeatIsCountedApartNotLost) {
  SequenceGaps g;
  for (std::uint64_t s : {1, 2, 2, 2, 3}) g.add(s);
  EXPECT_EQ(g.lost(), 0u);
  EXPECT_EQ(g.repeats(), 2u);
}

TEST(SequenceGaps, ALateSampleIsTakenBackOutOfTheLostCount) {
  SequenceGaps g;
  for (std::uint64_t s : {1, 2, 5, 3, 6}) g.add(s);  // 3 and 4 missed at 5; 3 arrives late
  EXPECT_EQ(g.lost(), 1u);
  EXPECT_EQ(g.late(), 1u);
}

TEST(SequenceGaps, AFarBackwardJumpIsARestartOfTheProducer) {
  SequenceGaps g;
  for (std::uint64_t s : {50000, 50001, 50003}) g.add(s);
  g.add(0);  // the plant restarted
  g.add(1);
  g.add(4);
  EXPECT_EQ(g.restarts(), 1u);
  EXPECT_EQ(g.lost(), 1u + 2u);
}

TEST(SequenceGaps, ALateSampleWithNothingCountedLostLeavesTheCountAtZero) {
  SequenceGaps g;
  g.add(10);
  g.add(9);
  EXPECT_EQ(g.lost(), 0u);
  EXPECT_EQ(g.late(), 1u);
}

}  // namespace pivot
