#pragma once
// The live view's table of services, from their ServiceStatus heartbeats alone: what each
// service is doing, and what the stack repaired. Pure: heartbeats and time passed in.
//
// Behaviour, case by case (tests/viz/service_table_test.cpp):
//   * The newest heartbeat of each service name is its row; its age is the time since it came.
//   * A heartbeat of a known name from another pid is a restart (a new process under the
//     name: the supervisor restarted it): counted per name, with the time since the newest.
//   * A row silent for longer than silent_s is shown as SILENT (hung, stopped or gone), whatever
//     state its last heartbeat said; a row silent for forget_s is dropped (a service of an
//     earlier run), its restarts with it.
//   * A service's own helpers it started again (ServiceStatus.helper_restarts: the plant's
//     command relay) are shown in its row and counted in the restarts, apart from its own.
//   * At most max_services rows; a new name beyond that replaces the stalest row.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "pivot/viz/view_update.hpp"

namespace pivot::viz {

struct Heartbeat {
  std::string name, state;
  std::int32_t pid = 0;
  double uptime_s = 0, loop_rate_hz = 0;
  unsigned long long rejected = 0, inputs_lost = 0, fallbacks = 0, source_switches = 0;
  std::string last_error;
  unsigned long long helper_restarts = 0;  // ServiceStatus.helper_restarts (the plant's command relay)
};

struct ServiceTableConfig {
  double silent_s = 1.5;  // ServiceStatus is published at >= 2 Hz
  double forget_s = 60;
  std::size_t max_services = 64;
};

class ServiceTable {
 public:
  explicit ServiceTable(ServiceTableConfig config = {}) : config_(config) {}

  void heartbeat(const Heartbeat& h, double now);
  // The rows at `now` (age, SILENT, forgetting applied).
  std::map<std::string, ServiceView> rows(double now);
  unsigned long long restarts() const;  // over all rows: new processes and the helpers they started again

 private:
  struct Row {
    Heartbeat last;
    double at = 0;
    unsigned long long restarts = 0;
    double restarted_at = -1;
  };
  ServiceTableConfig config_;
  std::map<std::string, Row> rows_;
};

}  // namespace pivot::viz
