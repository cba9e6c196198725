#pragma once
// The `service:` section every service's config file has: name, DDS domain, heartbeat period,
// how input samples are delivered, and where the service runs (cores, scheduling, memory).
#include <string>
#include <vector>

#include "pivot/config/yaml_reader.hpp"

namespace pivot {

// listener: the input handler runs in Cyclone's receive thread; waitset: in the service's loop.
enum class InputDelivery { Listener, Waitset };
InputDelivery parse_input_delivery(const std::string& text);  // throws std::invalid_argument
const char* input_delivery_name(InputDelivery d);

// Where and how a service's threads run (pivot/realtime/cpu_placement.hpp carries it out).
struct CpuPlacement {
  std::vector<int> cpus;            // empty: any core
  int fifo_priority = 0;            // SCHED_FIFO priority 1..98; 0: the normal scheduler
  int receive_fifo_priority = 0;    // SCHED_FIFO priority of the DDS receive threads (recv, recvUC) once
                                    // they exist; 0: fifo_priority, like every thread of the service
  std::vector<int> receive_cpus;    // cores of the DDS receive threads once they exist; empty: the service's cpus
                                    // (the plant's: "0,1", so a stalled core 0 does not hold up a standby lane's commands)
  bool lock_memory = false;         // mlockall(MCL_CURRENT | MCL_FUTURE)
  std::vector<int> idle_poll_cpus;  // cores kept out of their idle halt (pivot/realtime/idle_poller.hpp); empty: none
};

struct ServiceSection {
  std::string name;  // with "-<lane>" appended in a lane other than the primary's
  std::string lane;  // empty: the primary lane ($PIVOT_LANE)
  int domain = 0;
  double status_period_s = 0.5;
  InputDelivery delivery = InputDelivery::Listener;
  CpuPlacement placement;
};
ServiceSection load_service_section(const YamlReader& config, const std::string& default_name);

// The name of a lane-internal topic (RobotState, GaitReference, MpcDiagnostics): `base` in the
// primary lane, `base` + "_" + lane in another, so two controller lanes never mix their inputs.
std::string lane_topic(const std::string& base, const std::string& lane);

}  // namespace pivot
