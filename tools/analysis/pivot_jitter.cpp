// pivot_jitter: the machine's own floor under the plant's deadline misses, measured the way
// the plant runs (pinned, SCHED_FIFO where permitted, memory locked):
//   * spin: a thread that never sleeps, reading the clock; a gap over 1 ms is time the core
//     was taken away (a hypervisor preempting the vCPU, an interrupt storm). No software in
//     the process can avoid these: each is a deadline miss a 1 kHz loop would suffer.
//   * timer (first): a 1 kHz sleep_until loop like the plant's (pivot::TickPacer); how late it
//     wakes, and its deadline misses with nothing else running.
//   * either of two cores (--cores A,B): the same timer loop on each of two cores at once; a
//     tick is late only if both wake late. The floor of any design that could serve a tick
//     from whichever core wakes first: the hypervisor taking both vCPUs at once.
// On a metered VM the spin (a full core) is throttled far more than a sleeping loop: both are
// reported; the timer's figure is the floor for the plant's misses.
// Usage: pivot_jitter [--seconds S] [--cpu N] [--cores A,B] [--fifo P] [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "pivot/cli/command_line.hpp"
#include "pivot/realtime/cpu_placement.hpp"
#include "pivot/latency/quantiles.hpp"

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

// Deadline misses by TickPacer's rule in a run of per-tick lateness on a fixed schedule: a
// stretch of ticks more than one period late is one miss (the pacer restarts its schedule).
std::uint64_t misses_of(const std::vector<double>& late_us, double period_us) {
  std::uint64_t n = 0;
  bool in_miss = false;
  for (double l : late_us) {
    if (l > period_us && !in_miss) ++n;
    in_miss = l > period_us;
  }
  return n;
}

struct TwoCores {
  std::uint64_t misses_first = 0, misses_either = 0;  // the first core alone; both cores late at once
  double either_p50 = 0, either_p99 = 0;
  std::vector<std::string> skipped;
};

// One 1 kHz timer thread per core on one shared schedule.
TwoCores two_cores(double seconds, int cpu_a, int cpu_b, const pivot::CpuPlacement& base) {
  const auto period = std::chrono::milliseconds(1);
  const std::size_t ticks = static_cast<std::size_t>(seconds * 1000);
  const auto start = Clock::now() + std::chrono::milliseconds(50);
  std::vector<std::vector<double>> late(2, std::vector<double>(ticks, 0));
  std::vector<std::string> skipped[2];
  auto body = [&](int k, int cpu) {
    pivot::CpuPlacement p = base;
    p.cpus = {cpu};
    p.lock_memory = false;
    skipped[k] = pivot::apply_cpu_placement(p).skipped;
    for (std::size_t i = 0; i < ticks; ++i) {
      const auto due = start + (i + 1) * period;
      std::this_thread::sleep_until(due);
      late[k][i] = std::chrono::duration<double, std::micro>(Clock::now() - due).count();
    }
  };
  std::thread a(body, 0, cpu_a), b(body, 1, cpu_b);
  a.join();
  b.join();
  TwoCores r;
  std::vector<double> either(ticks);
  pivot::StreamingQuantiles q(0.1, 1e8);
  for (std::size_t i = 0; i < ticks; ++i) {
    either[i] = std::min(late[0][i], late[1][i]);
    q.add(either[i]);
  }
  r.misses_first = misses_of(late[0], 1000);
  r.misses_either = misses_of(either, 1000);
  r.either_p50 = q.percentile(50);
  r.either_p99 = q.percentile(99);
  for (auto& s : skipped) r.skipped.insert(r.skipped.end(), s.begin(), s.end());
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10;
  std::string json;
  std::vector<int> cores;  // --cores A,B: the two-core phase
  pivot::CpuPlacement place;
  place.cpus = {0};
  place.fifo_priority = 80;
  place.lock_memory = true;
  CLI::App app(
      "The machine's floor under deadline misses: the core taken away from a spinning SCHED_FIFO thread, and 1 kHz "
      "timer lateness; with --cores A,B also how often both cores are late at once.",
      "pivot_jitter");
  int cpu = 0;
  app.add_option("--seconds", seconds, "measure this long")->check(pivot::cli::Positive)->capture_default_str();
  app.add_option("--cpu", cpu, "the core of the one-core phase")->check(pivot::cli::NonNegativeInteger)->capture_default_str();
  app.add_option("--cores", cores, "two cores, e.g. 0,1: the two-core phase")
      ->delimiter(',')
      ->expected(2)
      ->check(pivot::cli::NonNegativeInteger);
  app.add_option("--fifo", place.fifo_priority, "SCHED_FIFO priority (0: normal scheduler)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--json", json, "write the figures to this file");
  if (const std::optional<int> exit = pivot::cli::parse(app, argc, argv)) return *exit;
  place.cpus = {cpu};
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
  TwoCores two;
  if (!cores.empty()) {
    two = two_cores(seconds / 2, cores[0], cores[1], place);
    for (const auto& s : two.skipped) std::printf("pivot_jitter: two cores: skipped: %s\n", s.c_str());
  }
  const Gaps g = spin(seconds / 2);  // after the timers: spinning uses the CPU budget a hypervisor may meter
  const double per_min = 60.0 / (seconds / 2);
  std::printf("spin (%.0f s): %llu gaps > 100 us, %llu gaps > 1 ms (%.0f per minute), longest %.0f us\n", seconds / 2,
              static_cast<unsigned long long>(g.over_100us), static_cast<unsigned long long>(g.over_1ms), g.over_1ms * per_min, g.max_us);
  std::printf("1 kHz timer (%.0f s): wakes late by p50 %.1f us, p99 %.1f us, max %.0f us; %llu deadline misses (%.0f per minute)\n",
              seconds / 2, late.percentile(50), late.percentile(99), late.percentile(100), static_cast<unsigned long long>(misses),
              misses * per_min);
  if (!cores.empty())
    std::printf(
        "1 kHz timer on cores %d and %d at once (%.0f s): core %d alone %llu misses (%.0f per minute); both late at once "
        "%llu (%.0f per minute); the earlier of the two wakes late by p50 %.1f us, p99 %.1f us\n",
        cores[0], cores[1], seconds / 2, cores[0], static_cast<unsigned long long>(two.misses_first), two.misses_first * per_min,
        static_cast<unsigned long long>(two.misses_either), two.misses_either * per_min, two.either_p50, two.either_p99);
  if (!json.empty()) {
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "{\n  \"seconds\": %.1f,\n  \"spin_gaps_over_100us\": %llu,\n  \"spin_gaps_over_1ms\": %llu,\n"
                  "  \"spin_gaps_over_1ms_per_minute\": %.1f,\n  \"spin_longest_gap_us\": %.0f,\n  \"timer_late_us_p50\": %.1f,\n"
                  "  \"timer_late_us_p99\": %.1f,\n  \"timer_late_us_max\": %.0f,\n  \"timer_deadline_misses\": %llu,\n"
                  "  \"timer_deadline_misses_per_minute\": %.1f,\n  \"placement_skipped\": %zu",
                  seconds, static_cast<unsigned long long>(g.over_100us), static_cast<unsigned long long>(g.over_1ms), g.over_1ms * per_min,
                  g.max_us, late.percentile(50), late.percentile(99), late.percentile(100), static_cast<unsigned long long>(misses),
                  misses * per_min, o.skipped.size());
    std::string out = buf;
    if (!cores.empty()) {
      std::snprintf(buf, sizeof buf,
                    ",\n  \"two_cores_first_misses_per_minute\": %.1f,\n  \"two_cores_either_misses_per_minute\": %.1f,\n"
                    "  \"two_cores_either_late_us_p99\": %.1f",
                    two.misses_first * per_min, two.misses_either * per_min, two.either_p99);
      out += buf;
    }
    std::ofstream(json) << out << "\n}\n";
  }
  return 0;
}
