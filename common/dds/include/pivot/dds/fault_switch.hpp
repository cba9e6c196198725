#pragma once
// A stage's injected misbehaviour, for fault tests and `pivot fault STAGE garbage|mute`
// (docs/operations.md). Off unless the process runs with $PIVOT_FAULT_INJECTION=1 (pivot up
// --fault-injection): then SIGUSR1 toggles garbage (the stage's answers carry a value the
// next stage must refuse: a NaN estimate or reference, a torque far beyond the limit) and
// SIGUSR2 toggles mute (the stage takes its inputs and keeps its ServiceStatus heartbeat, but
// answers nothing). Without it the two signals are ignored, so a stray signal never turns a
// stage on a robot into a fault. A signal-safe atomic; the status heartbeat logs each change.
namespace pivot::dds {

enum class InjectedFault { None, Garbage, Mute };
const char* injected_fault_name(InjectedFault f);

// Installs the handlers (service_main does) when $PIVOT_FAULT_INJECTION=1; true if installed.
bool install_fault_switch();
InjectedFault injected_fault();

}  // namespace pivot::dds
