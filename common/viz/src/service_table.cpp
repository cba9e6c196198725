#include "pivot/viz/service_table.hpp"

namespace pivot::viz {

void ServiceTable::heartbeat(const Heartbeat& h, double now) {
  auto it = rows_.find(h.name);
  if (it == rows_.end()) {
    if (rows_.size() >= config_.max_services) {
      auto stalest = rows_.begin();
      for (auto j = rows_.begin(); j != rows_.end(); ++j)
        if (j->second.at < stalest->second.at) stalest = j;
      rows_.erase(stalest);
    }
    it = rows_.emplace(h.name, Row{}).first;
  } else if (it->second.last.pid != h.pid) {
    ++it->second.restarts;
    it->second.restarted_at = now;
  }
  it->second.last = h;
  it->second.at = now;
}

std::map<std::string, ServiceView> ServiceTable::rows(double now) {
  std::map<std::string, ServiceView> out;
  for (auto it = rows_.begin(); it != rows_.end();) {
    const Row& r = it->second;
    const double age = now - r.at;
    if (age > config_.forget_s) {
      it = rows_.erase(it);
      continue;
    }
    ServiceView v;
    v.state = age > config_.silent_s ? "SILENT" : r.last.state;
    v.loop_rate_hz = r.last.loop_rate_hz;
    v.rejected = r.last.rejected;
    v.inputs_lost = r.last.inputs_lost;
    v.fallbacks = r.last.fallbacks;
    v.source_switches = r.last.source_switches;
    v.helper_restarts = r.last.helper_restarts;
    v.last_error = r.last.last_error;
    v.age_s = age;
    v.pid = r.last.pid;
    v.uptime_s = r.last.uptime_s + age;
    v.restarts = r.restarts;
    v.since_restart_s = r.restarted_at < 0 ? -1 : now - r.restarted_at;
    out.emplace(it->first, std::move(v));
    ++it;
  }
  return out;
}

unsigned long long ServiceTable::restarts() const {
  unsigned long long n = 0;
  for (const auto& [name, r] : rows_) n += r.restarts + r.last.helper_restarts;
  return n;
}

}  // namespace pivot::viz
