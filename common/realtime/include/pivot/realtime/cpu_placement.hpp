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

// Threads that stay at the normal scheduler whatever the placement: DDS Security's handshake
// state machine ("fsm"). Its authentication of a participant that joins (a restarted stage:
// signatures and key agreement) ran up to 1.7 ms at a time at the stage's SCHED_FIFO priority,
// several in a row, and held lane a's chain on core 0 while another lane's stages restarted
// (docs/operations.md "Handshakes at the stages' priority"). It is not on the data path.
bool stays_at_normal_scheduler(const std::string& thread_name);
// Those threads of this process back to SCHED_OTHER: a thread created by a SCHED_FIFO thread
// inherits its policy (Cyclone makes the handshake thread at the first handshake, in a receive
// thread). threads_found: such threads seen, whatever their policy; applied: the ones moved.
// Lowering needs no privilege.
PlacementOutcome keep_off_fifo();
// keep_off_fifo() at each check() until it has seen a handshake thread, then nothing: called
// from a service's periodic work (its heartbeat) while it is secured.
class HandshakeThreadWatch {
 public:
  PlacementOutcome check() {
    if (seen_) return {};
    PlacementOutcome o = keep_off_fifo();
    seen_ = o.threads_found > 0;
    return o;
  }
  bool seen() const { return seen_; }

 private:
  bool seen_ = false;
};

// SCHED_FIFO `priority` for this process's threads whose name (comm) is one of `names`, e.g.
// Cyclone's receive threads "recv" and "recvUC" once the participant exists. No such thread,
// or not permitted: skipped, and said so.
PlacementOutcome set_thread_priority(const std::vector<std::string>& names, int priority);
// The same for the cores of those threads (sched_setaffinity of each).
PlacementOutcome set_thread_cpus(const std::vector<std::string>& names, const std::vector<int>& cpus);

}  // namespace pivot
