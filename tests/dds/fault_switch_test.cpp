// Injected faults (common/dds/include/pivot/dds/fault_switch.hpp): which samples the
// step-start silence leaves unanswered, and its environment switch.
#include <gtest/gtest.h>

#include <cstdlib>

#include "pivot/dds/fault_switch.hpp"

using pivot::dds::StepStartSilence;

TEST(FaultSwitch, StepStartSilenceLeavesTheFirstSamplesOfEveryStepUnanswered) {
  StepStartSilence s(2);
  EXPECT_TRUE(s.silence(0));
  EXPECT_TRUE(s.silence(0));
  EXPECT_FALSE(s.silence(0));
  EXPECT_FALSE(s.silence(0));
  EXPECT_TRUE(s.silence(1)) << "a new step";
  EXPECT_TRUE(s.silence(1));
  EXPECT_FALSE(s.silence(1));
  EXPECT_TRUE(s.silence(0)) << "a restarted numbering is a new step too";
  EXPECT_EQ(s.silenced(), 5u);
  StepStartSilence off(0);
  EXPECT_FALSE(off.silence(0));
  EXPECT_EQ(off.silenced(), 0u);
}

TEST(FaultSwitch, StepStartSilenceNeedsFaultInjectionAndABoundedCount) {
  unsetenv("PIVOT_FAULT_INJECTION");
  setenv("PIVOT_FAULT_STEP_START_SILENCE", "3", 1);
  EXPECT_EQ(pivot::dds::step_start_silence(), 0) << "ignored unless fault injection is on";
  setenv("PIVOT_FAULT_INJECTION", "1", 1);
  EXPECT_EQ(pivot::dds::step_start_silence(), 3);
  for (const char* bad : {"21", "-1", "2x", "many"}) {
    setenv("PIVOT_FAULT_STEP_START_SILENCE", bad, 1);
    EXPECT_THROW(pivot::dds::step_start_silence(), std::invalid_argument) << bad;
  }
  unsetenv("PIVOT_FAULT_STEP_START_SILENCE");
  EXPECT_EQ(pivot::dds::step_start_silence(), 0);
  unsetenv("PIVOT_FAULT_INJECTION");
}
