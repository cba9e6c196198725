#pragma once
// Keeps cores out of their idle halt: one SCHED_IDLE thread per core that spins while nothing
// else wants the core (the in-process equivalent of booting with idle=poll). On a virtual
// machine a halted vCPU is woken by the hypervisor, and that wake-up is what makes a 1 kHz
// tick late and every DDS hop slow (pivot bench: the machine floor, docs/performance.md). The
// price: the cores show 100 % busy and draw full power. SCHED_IDLE yields to every other
// thread, so it takes no time from the stack. Off unless a config asks (idle_poll_cpus).
#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace pivot {

class IdlePoller {
 public:
  // Starts a spinner on each core; what could not be set up is listed in problems().
  explicit IdlePoller(const std::vector<int>& cpus);
  ~IdlePoller();  // stops and joins the spinners
  IdlePoller(const IdlePoller&) = delete;
  IdlePoller& operator=(const IdlePoller&) = delete;
  std::size_t spinners() const { return threads_.size(); }
  const std::vector<std::string>& problems() const { return problems_; }
  // Spin iterations so far (a test sees the spinners run).
  std::uint64_t spins() const { return spins_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> spins_{0};
  std::vector<std::thread> threads_;
  std::vector<std::string> problems_;
};

}  // namespace pivot
