#pragma once
// A stage's injected misbehaviour, for fault tests and `pivot fault STAGE garbage|mute`
// (docs/operations.md). Off unless the process runs with $PIVOT_FAULT_INJECTION=1 (pivot up
// --fault-injection): then SIGUSR1 toggles garbage (the stage's answers carry a value the
// next stage must refuse: a NaN estimate or reference, a torque far beyond the limit) and
// SIGUSR2 toggles mute (the stage takes its inputs and keeps its ServiceStatus heartbeat, but
// answers nothing). Without it the two signals are ignored, so a stray signal never turns a
// stage on a robot into a fault. A signal-safe atomic; the status heartbeat logs each change.
#include <cstdint>

#include "GaitReference.h"
#include "JointCommand.h"
#include "RobotState.h"

namespace pivot::dds {

enum class InjectedFault { None, Garbage, Mute };
const char* injected_fault_name(InjectedFault f);

// Installs the handlers (service_main does) when $PIVOT_FAULT_INJECTION=1; true if installed.
bool install_fault_switch();
InjectedFault injected_fault();

// A stage's answer under the injected fault: false when muted (write nothing); garbage turns
// it into one the next stage must refuse, unchanged otherwise (tests/dds/fault_switch_test.cpp).
bool with_injected_fault(pivot_msg_RobotState& m);     // the estimator: q[0] NaN
bool with_injected_fault(pivot_msg_GaitReference& m);  // the planner: Ly_star NaN
bool with_injected_fault(pivot_msg_JointCommand& m);   // the MPC: a torque command of 1e4 N m on joint 0, 40 x the limit

// A lane late at every impact, for tests of the plant's impact anticipation: with
// $PIVOT_FAULT_INJECTION=1, $PIVOT_FAULT_STEP_START_SILENCE=N makes the MPC answer nothing to
// the first N samples of every step (0 without both; N outside 0..20 throws std::invalid_argument).
int step_start_silence();

// Which samples that fault leaves unanswered, by the step index of the state answered.
class StepStartSilence {
 public:
  explicit StepStartSilence(int samples);  // logs the fault when samples > 0
  // True: this sample is one of the first `samples` of its step (counted).
  bool silence(std::uint32_t step_index) {
    if (!started_ || step_index != step_) step_ = step_index, started_ = true, seen_ = 0;
    if (seen_++ >= samples_) return false;
    ++silenced_;
    return true;
  }
  std::uint64_t silenced() const { return silenced_; }

 private:
  int samples_;
  bool started_ = false;
  std::uint32_t step_ = 0;
  int seen_ = 0;
  std::uint64_t silenced_ = 0;
};

}  // namespace pivot::dds
