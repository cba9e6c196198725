// Injected faults (common/dds/include/pivot/dds/fault_switch.hpp): which samples the
// step-start silence leaves unanswered, its environment switch, and what each stage's answer
// becomes under garbage and mute.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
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

TEST(FaultSwitch, GarbageSpoilsEachStagesAnswerAndMuteWithholdsIt) {
  setenv("PIVOT_FAULT_INJECTION", "1", 1);
  ASSERT_TRUE(pivot::dds::install_fault_switch());
  unsetenv("PIVOT_FAULT_INJECTION");
  pivot_msg_RobotState state{};
  pivot_msg_GaitReference ref{};
  pivot_msg_JointCommand cmd{};
  cmd.mode = pivot_msg_MODE_DAMPING;
  EXPECT_TRUE(pivot::dds::with_injected_fault(state)) << "no fault: written unchanged";
  EXPECT_EQ(state.q[0], 0.0);
  std::raise(SIGUSR1);  // garbage on
  ASSERT_EQ(pivot::dds::injected_fault(), pivot::dds::InjectedFault::Garbage);
  EXPECT_TRUE(pivot::dds::with_injected_fault(state));
  EXPECT_TRUE(std::isnan(state.q[0])) << "an estimate the planner and the MPC refuse";
  EXPECT_TRUE(pivot::dds::with_injected_fault(ref));
  EXPECT_TRUE(std::isnan(ref.params.Ly_star)) << "a reference the MPC refuses";
  EXPECT_TRUE(pivot::dds::with_injected_fault(cmd));
  EXPECT_EQ(cmd.mode, pivot_msg_MODE_TORQUE);
  EXPECT_EQ(cmd.torque[0], 1e4) << "40 x the 250 N m limit: the plant refuses it";
  std::raise(SIGUSR1);  // garbage off
  std::raise(SIGUSR2);  // mute on
  ASSERT_EQ(pivot::dds::injected_fault(), pivot::dds::InjectedFault::Mute);
  pivot_msg_JointCommand quiet{};
  EXPECT_FALSE(pivot::dds::with_injected_fault(quiet)) << "muted: nothing written";
  EXPECT_FALSE(pivot::dds::with_injected_fault(state));
  EXPECT_FALSE(pivot::dds::with_injected_fault(ref));
  EXPECT_EQ(quiet.torque[0], 0.0);
  std::raise(SIGUSR2);  // mute off
  EXPECT_EQ(pivot::dds::injected_fault(), pivot::dds::InjectedFault::None);
}
