#pragma once
// The real-time schedule of a fixed-rate loop: when to wake for the next tick, and which
// wake-ups count as deadline misses. Pure: the time is passed in.
//
// Behaviour (tests/plant/plant_stage_test.cpp):
//   * Ticks are due every 1/rate after the schedule's start, without drift.
//   * Asked more than one period after the tick that was due, the tick is a deadline miss:
//     counted, and the schedule restarts from now (no burst of catch-up ticks).
//   * restart(now) starts the schedule again (after a pause), without a miss.
#include <chrono>
#include <cstdint>

namespace pivot {

class TickPacer {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;

  explicit TickPacer(double rate_hz) : period_(std::chrono::nanoseconds(static_cast<long long>(1e9 / rate_hz))) {}

  void restart(TimePoint now) { next_ = now; }
  // The time at which the next tick is due (sleep until then).
  TimePoint next(TimePoint now) {
    next_ += period_;
    if (now > next_ + period_) {
      ++misses_;
      next_ = now;
    }
    return next_;
  }
  std::uint64_t misses() const { return misses_; }
  std::chrono::nanoseconds period() const { return period_; }

 private:
  std::chrono::nanoseconds period_;
  TimePoint next_{};
  std::uint64_t misses_ = 0;
};

}  // namespace pivot
