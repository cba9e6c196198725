#pragma once
// ServiceStatus heartbeat of a service (name-keyed, transient-local).
#include <chrono>
#include <cstdint>
#include <cstring>
#include <string>

#include "ServiceStatus.h"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/fault_switch.hpp"
#include "pivot/realtime/cpu_placement.hpp"

namespace pivot::dds {

// The name of a ServiceStatus.state as the IDL spells it without its prefix (RUNNING, FAULT, ...);
// "UNKNOWN" for a value no enumerator has (a peer may send any: its bytes are read, not the enum).
inline const char* service_state_name(const pivot_msg_ServiceState& s) {
  std::int32_t v = 0;
  static_assert(sizeof v == sizeof s);
  std::memcpy(&v, &s, sizeof v);
  switch (v) {
    case pivot_msg_STATE_STARTING: return "STARTING";
    case pivot_msg_STATE_READY: return "READY";
    case pivot_msg_STATE_RUNNING: return "RUNNING";
    case pivot_msg_STATE_DEGRADED: return "DEGRADED";
    case pivot_msg_STATE_STOPPING: return "STOPPING";
    case pivot_msg_STATE_FAULT: return "FAULT";
  }
  return "UNKNOWN";
}

struct ServiceCounters {
  std::uint64_t messages_in = 0;
  std::uint64_t messages_out = 0;
  std::uint64_t rejected = 0;
  std::uint64_t inputs_lost = 0;  // pivot::SequenceGaps of the stage's numbered input
  std::uint64_t deadline_misses = 0;
  std::uint64_t fallbacks = 0;
  std::uint64_t loops = 0;  // main loop iterations (for the rate)
  std::uint32_t input_writers = 0;
  std::uint64_t source_switches = 0;
  std::uint32_t helper_restarts = 0;  // the service's helper processes started again (plant: pivot_command_relay)
};

class StatusPublisher {
 public:
  StatusPublisher(const Participant& p, const std::string& name, double period_s);
  // Publishes if a period has passed since the last heartbeat (or if forced).
  void tick(pivot_msg_ServiceState state, const ServiceCounters& c, bool force = false);
  void set_error(const std::string& e) { last_error_ = e; }
  const std::string& last_error() const { return last_error_; }

 private:
  Topic topic_;
  Writer<pivot_msg_ServiceStatus> writer_;
  std::string name_;
  std::chrono::nanoseconds period_;
  std::chrono::steady_clock::time_point start_, last_;
  std::uint64_t last_loops_ = 0;
  std::string last_error_;
  InjectedFault fault_ = InjectedFault::None;
  // Secured: DDS Security's handshake thread is put back to the normal scheduler at the first
  // heartbeat that finds it (pivot/realtime/cpu_placement.hpp keep_off_fifo).
  bool secured_ = false;
  HandshakeThreadWatch handshake_thread_;
};

}  // namespace pivot::dds
