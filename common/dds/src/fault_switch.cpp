#include "pivot/dds/fault_switch.hpp"

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "pivot/log.hpp"

namespace pivot::dds {

namespace {
volatile std::sig_atomic_t g_fault = 0;  // 0 none, 1 garbage, 2 mute
void on_garbage(int) { g_fault = g_fault == 1 ? 0 : 1; }
void on_mute(int) { g_fault = g_fault == 2 ? 0 : 2; }
}  // namespace

const char* injected_fault_name(InjectedFault f) {
  switch (f) {
    case InjectedFault::None: return "none";
    case InjectedFault::Garbage: return "garbage";
    case InjectedFault::Mute: return "mute";
  }
  return "?";
}

bool install_fault_switch() {
  const char* e = std::getenv("PIVOT_FAULT_INJECTION");
  const bool on = e && std::strcmp(e, "1") == 0;
  std::signal(SIGUSR1, on ? on_garbage : SIG_IGN);
  std::signal(SIGUSR2, on ? on_mute : SIG_IGN);
  return on;
}

int step_start_silence() {
  const char* on = std::getenv("PIVOT_FAULT_INJECTION");
  const char* n = std::getenv("PIVOT_FAULT_STEP_START_SILENCE");
  if (!on || std::strcmp(on, "1") != 0 || !n || !*n) return 0;
  char* end = nullptr;
  const long v = std::strtol(n, &end, 10);
  if (*end || v < 0 || v > 20) throw std::invalid_argument(std::string("PIVOT_FAULT_STEP_START_SILENCE must be 0 .. 20, not '") + n + "'");
  return static_cast<int>(v);
}

InjectedFault injected_fault() {
  switch (g_fault) {
    case 1: return InjectedFault::Garbage;
    case 2: return InjectedFault::Mute;
    default: return InjectedFault::None;
  }
}

StepStartSilence::StepStartSilence(int samples) : samples_(samples) {
  if (samples > 0) log::warn("fault injection: the first ", samples, " samples of every step go unanswered");
}

namespace {
template <class Msg, class Garble>
bool apply(Msg& m, Garble garble) {
  const InjectedFault f = injected_fault();
  if (f == InjectedFault::Garbage) garble(m);
  return f != InjectedFault::Mute;
}
}  // namespace

bool with_injected_fault(pivot_msg_RobotState& m) {
  return apply(m, [](auto& x) { x.q[0] = std::numeric_limits<double>::quiet_NaN(); });
}
bool with_injected_fault(pivot_msg_GaitReference& m) {
  return apply(m, [](auto& x) { x.params.Ly_star = std::numeric_limits<double>::quiet_NaN(); });
}
bool with_injected_fault(pivot_msg_JointCommand& m) {
  return apply(m, [](auto& x) { x.mode = pivot_msg_MODE_TORQUE, x.torque[0] = 1e4; });
}

}  // namespace pivot::dds
