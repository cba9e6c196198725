// pivot_jitter: the machine's own floor under the plant's deadline misses, measured the way
// the plant runs (pinned, SCHED_FIFO where permitted, memory locked):
//   * spin: a thread that never sleeps, reading the clock; a gap over 1 ms is time the core
//     was taken away (a hypervisor preempting the vCPU, an interrupt storm). No software in
//     the process can avoid these: each is a deadline miss a 1 kHz loop would suffer.
//   * timer (first): a 1 kHz sleep_until loop like the plant's (pivot::TickPacer); how late it
//     wakes, and its deadline misses with nothing else running.
// On a metered VM the spin (a full core) is throttled far more than a sleeping loop: both are
// reported; the timer's figure is the floor for the plant's misses.
// Usage: pivot_jitter [--seconds S] [--cpu N] [--fifo P] [--json FILE]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "pivot/realtime/cpu_placement.hpp"
#include "pivot/sim/quantiles.hpp"

namespace {
using Clock = std::chrono::steady_clock;

struct Gaps {
  std::uint64_t over_100us = 0, over_1ms = 0;
  double max_us = 0;
};

Gaps spin(double seconds) {
  Gaps g;
  const auto t0 = Clock::now();
  auto last = t0;
  while (last - t0 < std::chrono::duration<double>(seconds)) {
    const auto now = Clock::now();
    const double d = std::chrono::duration<double, std::micro>(now - last).count();
    last = now;
    if (d > 100) ++g.over_100us;
    if (d > 1000) ++g.over_1ms;
    if (d > g.max_us) g.max_us = d;
  }
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10;
  std::string json;
  pivot::CpuPlacement place;
  place.cpus = {0};
  place.fifo_priority = 80;
  place.lock_memory = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--cpu" && i + 1 < argc) place.cpus = {std::atoi(argv[++i])};
    else if (a == "--fifo" && i + 1 < argc) place.fifo_priority = std::atoi(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json = argv[++i];
    else {
      std::fprintf(stderr, "usage: pivot_jitter [--seconds S] [--cpu N] [--fifo P (0: normal scheduler)] [--json FILE]\n");
      return 2;
    }
  }
  const pivot::PlacementOutcome o = pivot::apply_cpu_placement(place);
  for (const auto& s : o.applied) std::printf("pivot_jitter: %s\n", s.c_str());
  for (const auto& s : o.skipped) std::printf("pivot_jitter: skipped: %s\n", s.c_str());
  pivot::StreamingQuantiles late(0.1, 1e8);
  std::uint64_t misses = 0, ticks = 0;
  const auto period = std::chrono::milliseconds(1);
  auto next = Clock::now();
  const auto end = next + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds / 2));
  while (next < end) {
    next += period;
    std::this_thread::sleep_until(next);
    const auto now = Clock::now();
    const double us = std::chrono::duration<double, std::micro>(now - next).count();
    late.add(us);
    ++ticks;
    if (now > next + period) {  // TickPacer's deadline miss
      ++misses;
      next = now;
    }
  }
  const Gaps g = spin(seconds / 2);  // after the timer: spinning uses the CPU budget a hypervisor may meter
  const double per_min = 60.0 / (seconds / 2);
  std::printf("spin (%.0f s): %llu gaps > 100 us, %llu gaps > 1 ms (%.0f per minute), longest %.0f us\n", seconds / 2,
              static_cast<unsigned long long>(g.over_100us), static_cast<unsigned long long>(g.over_1ms), g.over_1ms * per_min, g.max_us);
  std::printf("1 kHz timer (%.0f s): wakes late by p50 %.1f us, p99 %.1f us, max %.0f us; %llu deadline misses (%.0f per minute)\n",
              seconds / 2, late.percentile(50), late.percentile(99), late.percentile(100), static_cast<unsigned long long>(misses),
              misses * per_min);
  if (!json.empty()) {
    std::ofstream f(json);
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "{\n  \"seconds\": %.1f,\n  \"spin_gaps_over_100us\": %llu,\n  \"spin_gaps_over_1ms\": %llu,\n"
                  "  \"spin_gaps_over_1ms_per_minute\": %.1f,\n  \"spin_longest_gap_us\": %.0f,\n  \"timer_late_us_p50\": %.1f,\n"
                  "  \"timer_late_us_p99\": %.1f,\n  \"timer_late_us_max\": %.0f,\n  \"timer_deadline_misses\": %llu,\n"
                  "  \"timer_deadline_misses_per_minute\": %.1f,\n  \"placement_skipped\": %zu\n}\n",
                  seconds, static_cast<unsigned long long>(g.over_100us), static_cast<unsigned long long>(g.over_1ms), g.over_1ms * per_min,
                  g.max_us, late.percentile(50), late.percentile(99), late.percentile(100), static_cast<unsigned long long>(misses),
                  misses * per_min, o.skipped.size());
    f << buf;
  }
  return 0;
}
