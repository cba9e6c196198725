#include "pivot/realtime/idle_poller.hpp"

#include <pthread.h>
#include <sched.h>

#include <unistd.h>

namespace pivot {

IdlePoller::IdlePoller(const std::vector<int>& cpus) {
  for (int cpu : cpus) {
    threads_.emplace_back([this, cpu] {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
      pthread_setaffinity_np(pthread_self(), sizeof set, &set);
      sched_param sp{};
      pthread_setschedparam(pthread_self(), SCHED_IDLE, &sp);
      std::uint64_t n = 0;
      while (!stop_.load(std::memory_order_relaxed)) {
        __builtin_ia32_pause();
        if (++n % 4096 == 0) spins_.fetch_add(4096, std::memory_order_relaxed);
      }
    });
    if (cpu < 0 || cpu >= sysconf(_SC_NPROCESSORS_ONLN))
      problems_.push_back("core " + std::to_string(cpu) + " does not exist: its poller spins on any core");
  }
}

IdlePoller::~IdlePoller() {
  stop_ = true;
  for (auto& t : threads_) t.join();
}

}  // namespace pivot
