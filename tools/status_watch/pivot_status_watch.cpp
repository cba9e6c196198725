// pivot_status_watch: the supervisor's eyes on the bus. Prints one line per ServiceStatus
// heartbeat on stdout, "<name> <pid> <state> <uptime_s> <stamp_ns>", for `pivot up`
// (deploy/tools/supervision.py decides what to do with them). Runs until SIGTERM / SIGINT.
// A heartbeat is the named service's only if its writer is in the partition of that name, which
// DDS Security grants to that service's identity alone (pivot/dds/authority.hpp): any other is
// refused, counted and logged, never printed, so a stage cannot fake another's heartbeat.
#include <cstdio>

#include "ServiceStatus.h"
#include "pivot/dds/authority.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/log.hpp"

using namespace pivot;

int main(int argc, char** argv) {
  const dds::ServiceSpec spec{"status_watch", "plant.yaml", "Prints ServiceStatus heartbeats, one line each.", {}};
  return dds::service_main(argc, argv, spec, [](const dds::ServiceArgs& args) {
    const int domain = dds::domain_from_env(args.domain.value_or(0));
    dds::Participant p(domain);
    dds::Topic topic(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status());
    dds::Reader<pivot_msg_ServiceStatus> reader(p, topic, dds::qos::status_reader());
    std::printf("watching ServiceStatus on domain %d\n", domain);
    std::fflush(stdout);
    dds::WriterPartitions partitions;
    std::uint64_t refused = 0;
    while (!dds::stop_requested()) {
      if (!reader.wait(std::chrono::milliseconds(100))) continue;
      dds_sample_info_t info;
      while (auto s = reader.take(info)) {
        // Names are service names (no blanks); anything else is shown quoted-free but safe.
        std::string name(s->name);
        for (char& c : name)
          if (c <= ' ') c = '_';
        const std::vector<std::string>& from = partitions.of(reader.get(), info.publication_handle);
        if (!dds::heartbeat_authorized(s->name, from)) {
          if (++refused <= 20 || refused % 1000 == 0)
            log::warn("refused heartbeat #", refused, " naming '", name, "' (pid ", s->pid, ") from a writer in partition '",
                      from.empty() ? std::string("(unknown)") : from.front(),
                      "': a heartbeat is only its service's from the partition of its name");
          continue;
        }
        std::printf("%s %d %s %.3f %lld\n", name.c_str(), s->pid, dds::service_state_name(s->state), s->uptime_s,
                    static_cast<long long>(s->stamp_ns));
      }
      std::fflush(stdout);
    }
    log::info("stopped; ", refused, " heartbeats refused (named another service than their writer's partition)");
    return 0;
  });
}
