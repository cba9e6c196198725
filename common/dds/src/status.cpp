#include "pivot/dds/status.hpp"

#include "pivot/dds/delay_line.hpp"
#include "pivot/log.hpp"
#include "pivot/realtime/cpu_placement.hpp"

#include <unistd.h>

namespace pivot::dds {

StatusPublisher::StatusPublisher(const Participant& p, const std::string& name, double period_s)
    : topic_(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", qos::status()),
      writer_(p, topic_, qos::status_writer(name)),
      name_(name),
      period_(std::chrono::nanoseconds(static_cast<long long>(period_s * 1e9))),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      secured_(!p.identity().empty()) {}

void StatusPublisher::tick(pivot_msg_ServiceState state, const ServiceCounters& c, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < period_) return;
  const double dt = std::chrono::duration<double>(now - last_).count();
  if (secured_) {  // made at the first handshake, inheriting its maker's SCHED_FIFO
    const PlacementOutcome o = handshake_thread_.check();
    for (const std::string& line : o.applied) log::info("placement: ", line);
    for (const std::string& line : o.skipped) log::warn("placement: ", line);
  }
  if (const InjectedFault f = injected_fault(); f != fault_) {  // pivot fault STAGE garbage|mute
    fault_ = f;
    if (f == InjectedFault::None)
      log::warn("fault injection: off, answering normally");
    else
      log::warn("fault injection: ", injected_fault_name(f), f == InjectedFault::Garbage ? " answers" : ": answering nothing");
    if (f != InjectedFault::None) set_error(std::string("fault injected: ") + injected_fault_name(f));
  }
  pivot_msg_ServiceStatus s{};
  set_string(s.name, name_);
  s.pid = static_cast<int32_t>(getpid());
  s.state = state;
  s.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  s.uptime_s = std::chrono::duration<double>(now - start_).count();
  s.loop_rate_hz = dt > 0 ? static_cast<double>(c.loops - last_loops_) / dt : 0;
  s.messages_in = c.messages_in;
  s.messages_out = c.messages_out;
  s.rejected = c.rejected;
  s.inputs_lost = c.inputs_lost;
  s.deadline_misses = c.deadline_misses;
  s.fallbacks = c.fallbacks;
  s.input_writers = c.input_writers;
  s.source_switches = c.source_switches;
  s.helper_restarts = c.helper_restarts;
  set_string(s.last_error, last_error_);
  writer_.write(s);
  last_ = now;
  last_loops_ = c.loops;
}

DelayInjection load_delay_injection(const YamlReader& f) {
  f.only_keys({"delay_fraction", "delay_s", "seed"});
  DelayInjection d;
  d.fraction = f.number("delay_fraction", 0.0);
  d.delay_s = f.number("delay_s", 0.0);
  d.seed = static_cast<unsigned>(f.number("seed", 1));
  if (!(d.fraction >= 0 && d.fraction <= 1)) f.fail("delay_fraction", "must be in [0, 1]");
  if (!(d.delay_s >= 0 && d.delay_s <= 1)) f.fail("delay_s", "must be in [0, 1] s");
  return d;
}

}  // namespace pivot::dds
