#include "pivot/realtime/cpu_placement.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace pivot {

namespace {
void lock_memory(PlacementOutcome& out) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
    out.applied.push_back("memory locked (mlockall)");
  else
    out.skipped.push_back(std::string("mlockall not permitted (") + std::strerror(errno) + "): memory may page");
}
}  // namespace

PlacementOutcome apply_cpu_placement(const CpuPlacement& p, FifoAt fifo) {
  PlacementOutcome out;
  if (!p.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::string list;
    for (int c : p.cpus) {
      CPU_SET(c, &set);
      if (!list.empty()) list += ',';
      list += std::to_string(c);
    }
    if (sched_setaffinity(0, sizeof set, &set) == 0)
      out.applied.push_back("pinned to cores " + list);
    else
      out.skipped.push_back("pinning to cores " + list + " failed (" + std::strerror(errno) + "): any core");
  }
  if (p.fifo_priority > 0 && fifo == FifoAt::Later) {
    if (p.lock_memory) lock_memory(out);
    out.applied.push_back("SCHED_FIFO " + std::to_string(p.fifo_priority) + " once started");
  } else if (p.fifo_priority > 0) {
    // Memory first: locking a process's pages faults them all in, which at SCHED_FIFO on a
    // shared core would starve the stages already running there (a restarted stage beside a
    // walking stack: measured as the plant's 20 ms watchdog firing).
    if (p.lock_memory) lock_memory(out);
    sched_param sp{};
    sp.sched_priority = p.fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0)
      out.applied.push_back("SCHED_FIFO priority " + std::to_string(p.fifo_priority));
    else
      out.skipped.push_back("SCHED_FIFO " + std::to_string(p.fifo_priority) + " not permitted (" + std::strerror(errno) +
                            "): normal scheduler");
  } else if (p.lock_memory) {
    lock_memory(out);
  }
  return out;
}

bool stays_at_normal_scheduler(const std::string& thread_name) { return thread_name == "fsm"; }

PlacementOutcome keep_off_fifo() {
  PlacementOutcome out;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::string comm;
    std::getline(std::ifstream(task.path() / "comm"), comm);
    if (!stays_at_normal_scheduler(comm)) continue;
    ++out.threads_found;
    const pid_t tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    if (sched_getscheduler(tid) == SCHED_OTHER) continue;
    sched_param sp{};
    sp.sched_priority = 0;
    if (sched_setscheduler(tid, SCHED_OTHER, &sp) == 0)
      out.applied.push_back("thread " + comm + " (" + std::to_string(tid) + ") at the normal scheduler");
    else
      out.skipped.push_back("thread " + comm + " (" + std::to_string(tid) + ") stays SCHED_FIFO (" + std::strerror(errno) + ")");
  }
  return out;
}

PlacementOutcome enter_fifo(const CpuPlacement& p) {
  PlacementOutcome out;
  if (p.fifo_priority <= 0) return out;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    if (sched_getscheduler(tid) != SCHED_OTHER) continue;
    std::string comm;
    std::getline(std::ifstream(task.path() / "comm"), comm);
    if (stays_at_normal_scheduler(comm)) continue;
    const bool receive = comm == "recv" || comm == "recvUC" || comm == "recvMC";
    sched_param sp{};
    sp.sched_priority = receive && p.receive_fifo_priority > 0 ? p.receive_fifo_priority : p.fifo_priority;
    ++out.threads_found;
    if (sched_setscheduler(tid, SCHED_FIFO, &sp) != 0) {
      out.skipped.push_back("SCHED_FIFO " + std::to_string(sp.sched_priority) + " for thread " + comm + " not permitted (" +
                            std::strerror(errno) + "): normal scheduler");
      return out;  // the same for every thread
    }
  }
  out.applied.push_back("SCHED_FIFO " + std::to_string(p.fifo_priority) + " for " + std::to_string(out.threads_found) + " threads" +
                        (p.receive_fifo_priority > 0 ? " (receive threads " + std::to_string(p.receive_fifo_priority) + ")" : ""));
  return out;
}

PlacementOutcome set_thread_priority(const std::vector<std::string>& names, int priority) {
  PlacementOutcome out;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::string comm;
    std::getline(std::ifstream(task.path() / "comm"), comm);
    if (std::find(names.begin(), names.end(), comm) == names.end()) continue;
    ++out.threads_found;
    const pid_t tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    sched_param sp{};
    sp.sched_priority = priority;
    const std::string what = "thread " + comm + " (" + std::to_string(tid) + ") at SCHED_FIFO " + std::to_string(priority);
    if (sched_setscheduler(tid, SCHED_FIFO, &sp) == 0)
      out.applied.push_back(what);
    else
      out.skipped.push_back(what + " not permitted (" + std::strerror(errno) + ")");
  }
  if (out.threads_found == 0) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    out.skipped.push_back("no thread named " + list + " in this process: priority " + std::to_string(priority) + " not set");
  }
  return out;
}

PlacementOutcome set_thread_cpus(const std::vector<std::string>& names, const std::vector<int>& cpus) {
  PlacementOutcome out;
  std::string list;
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus) {
    CPU_SET(c, &set);
    if (!list.empty()) list += ',';
    list += std::to_string(c);
  }
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::string comm;
    std::getline(std::ifstream(task.path() / "comm"), comm);
    if (std::find(names.begin(), names.end(), comm) == names.end()) continue;
    ++out.threads_found;
    const pid_t tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    const std::string what = "thread " + comm + " (" + std::to_string(tid) + ") on cores " + list;
    if (sched_setaffinity(tid, sizeof set, &set) == 0)
      out.applied.push_back(what);
    else
      out.skipped.push_back(what + " not permitted (" + std::strerror(errno) + ")");
  }
  if (out.threads_found == 0) out.skipped.push_back("no receive thread in this process: cores " + list + " not set");
  return out;
}

}  // namespace pivot
