#pragma once
// Carries out a service's CpuPlacement (pivot/config/service_section.hpp) for the calling
// thread and every thread it creates afterwards (Cyclone's receive threads included, so call
// it before the first participant): pin to cores (sched_setaffinity), SCHED_FIFO
// (sched_setscheduler), mlockall. Each lever is tried on its own; one the system does not
// permit (no CAP_SYS_NICE, no RT budget in a container, RLIMIT_MEMLOCK) is skipped and said so,
// never fatal.
#include <string>
#include <vector>

#include "pivot/config/service_section.hpp"

namespace pivot {

struct PlacementOutcome {
  std::vector<std::string> applied;  // e.g. "pinned to cores 1"
  std::vector<std::string> skipped;  // e.g. "SCHED_FIFO 80 not permitted (Operation not permitted): normal scheduler"
};
PlacementOutcome apply_cpu_placement(const CpuPlacement& placement);

}  // namespace pivot
