#pragma once
// Fault injection for tests, off by default: a writer that holds a random fraction of its
// samples back for a fixed time before writing them, so that they arrive late and after
// newer ones (tests/stack/fault_kill_test.sh; this kernel has no netem to delay packets).
#include <chrono>
#include <cstdint>
#include <deque>
#include <random>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/dds/dds.hpp"

namespace pivot::dds {

struct DelayInjection {
  double fraction = 0;  // of the samples that are delayed, [0, 1]
  double delay_s = 0;   // how long they are held back
  unsigned seed = 1;
  bool active() const { return fraction > 0 && delay_s > 0; }
};
// The `fault_injection:` section of a service config (delay_fraction, delay_s, seed).
DelayInjection load_delay_injection(const YamlReader& section);

template <class T>
class DelayLine {
 public:
  using Clock = std::chrono::steady_clock;
  DelayLine(const Writer<T>& w, DelayInjection cfg) : w_(w), cfg_(cfg), rng_(cfg.seed) {}
  // Writes `s` now, or (with probability `fraction`) after `delay_s`.
  void write(const T& s) {
    flush();
    if (cfg_.active() && uniform_(rng_) < cfg_.fraction) {
      held_.push_back({Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg_.delay_s)), s});
      ++delayed_;
      return;
    }
    w_.write(s);
  }
  // Writes the held samples that are due.
  void flush() {
    const auto now = Clock::now();
    while (!held_.empty() && held_.front().due <= now) {
      w_.write(held_.front().sample);
      held_.pop_front();
    }
  }
  bool pending() const { return !held_.empty(); }
  std::uint64_t delayed() const { return delayed_; }

 private:
  struct Held {
    Clock::time_point due;
    T sample;
  };
  const Writer<T>& w_;
  DelayInjection cfg_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::deque<Held> held_;
  std::uint64_t delayed_ = 0;
};

}  // namespace pivot::dds
