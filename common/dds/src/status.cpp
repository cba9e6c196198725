#include "pivot/dds/status.hpp"

#include <unistd.h>

namespace pivot::dds {

StatusPublisher::StatusPublisher(const Participant& p, const std::string& name, double period_s)
    : topic_(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", qos::status()),
      writer_(p, topic_, qos::status()),
      name_(name),
      period_(std::chrono::nanoseconds(static_cast<long long>(period_s * 1e9))),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void StatusPublisher::tick(pivot_msg_ServiceState state, const ServiceCounters& c, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < period_) return;
  const double dt = std::chrono::duration<double>(now - last_).count();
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
  s.deadline_misses = c.deadline_misses;
  s.fallbacks = c.fallbacks;
  s.input_writers = c.input_writers;
  s.source_switches = c.source_switches;
  set_string(s.last_error, last_error_);
  writer_.write(s);
  last_ = now;
  last_loops_ = c.loops;
}

}  // namespace pivot::dds
