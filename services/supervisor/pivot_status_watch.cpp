// pivot_status_watch: the supervisor's eyes on the bus. Prints one line per ServiceStatus
// heartbeat on stdout, "<name> <pid> <state> <uptime_s> <stamp_ns>", for `pivot up`
// (deploy/tools/supervision.py decides what to do with them). Runs until SIGTERM / SIGINT.
#include <cstdio>

#include "ServiceStatus.h"
#include "pivot/dds/service.hpp"

using namespace pivot;

namespace {
const char* state_name(pivot_msg_ServiceState s) {
  switch (s) {
    case pivot_msg_STATE_STARTING: return "starting";
    case pivot_msg_STATE_READY: return "ready";
    case pivot_msg_STATE_RUNNING: return "running";
    case pivot_msg_STATE_DEGRADED: return "degraded";
    case pivot_msg_STATE_STOPPING: return "stopping";
    case pivot_msg_STATE_FAULT: return "fault";
  }
  return "unknown";
}
}  // namespace

int main(int argc, char** argv) {
  const dds::ServiceSpec spec{"status_watch", "plant.yaml", "Prints ServiceStatus heartbeats, one line each.", {}};
  return dds::service_main(argc, argv, spec, [](const dds::ServiceArgs& args) {
    const int domain = dds::domain_from_env(args.domain.value_or(0));
    dds::Participant p(domain);
    dds::Topic topic(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status());
    dds::Reader<pivot_msg_ServiceStatus> reader(p, topic, dds::qos::status());
    std::printf("watching ServiceStatus on domain %d\n", domain);
    std::fflush(stdout);
    while (!dds::stop_requested()) {
      if (!reader.wait(std::chrono::milliseconds(100))) continue;
      while (auto s = reader.take()) {
        // Names are service names (no blanks); anything else is shown quoted-free but safe.
        std::string name(s->name);
        for (char& c : name)
          if (c <= ' ') c = '_';
        std::printf("%s %d %s %.3f %lld\n", name.c_str(), s->pid, state_name(s->state), s->uptime_s,
                    static_cast<long long>(s->stamp_ns));
      }
      std::fflush(stdout);
    }
    return 0;
  });
}
