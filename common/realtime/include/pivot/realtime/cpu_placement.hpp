#pragma once
// Carries out a service's CpuPlacement (pivot/config/service_section.hpp) for the calling
// thread and every thread it creates afterwards (Cyclone's receive threads included, so call
// it before the first participant): pin to cores (sched_setaffinity), SCHED_FIFO
// (sched_setscheduler), mlockall. Each lever is tried on its own; one the system does not
// permit (no CAP_SYS_NICE, no RT budget in a container, RLIMIT_MEMLOCK) is skipped and said so,
// never fatal.
#include <cstddef>
#include <string>
#include <vector>

#include "pivot/config/service_section.hpp"

namespace pivot {

struct PlacementOutcome {
  std::vector<std::string> applied;  // e.g. "pinned to cores 1"
  std::vector<std::string> skipped;  // e.g. "SCHED_FIFO 80 not permitted (Operation not permitted): normal scheduler"
  std::size_t threads_found = 0;     // set_thread_priority: the threads that had one of the names
};
// FifoAt::Later: pin and lock memory now, SCHED_FIFO only at enter_fifo() (a stage that starts
// beside a walking stack makes its threads, and faults their locked stacks in, at the normal
// scheduler, instead of starving the stages already running on its core).
enum class FifoAt { Now, Later };
PlacementOutcome apply_cpu_placement(const CpuPlacement& placement, FifoAt fifo = FifoAt::Now);
// SCHED_FIFO placement.fifo_priority for every thread of this process still at the normal
// scheduler (SCHED_OTHER; the idle poller's SCHED_IDLE threads stay), Cyclone's receive
// threads at receive_fifo_priority when that is set.
PlacementOutcome enter_fifo(const CpuPlacement& placement);

// SCHED_FIFO `priority` for this process's threads whose name (comm) is one of `names`, e.g.
// Cyclone's receive threads "recv" and "recvUC" once the participant exists. No such thread,
// or not permitted: skipped, and said so.
PlacementOutcome set_thread_priority(const std::vector<std::string>& names, int priority);
// The same for the cores of those threads (sched_setaffinity of each).
PlacementOutcome set_thread_cpus(const std::vector<std::string>& names, const std::vector<int>& cpus);

}  // namespace pivot
