#pragma once
// One fixed-rate tick schedule served by two threads on two cores: the primary wakes when a
// tick is due, the backup a grace period later, and whichever finds the tick not yet started
// runs it. On a VM that leaves the primary's core descheduled past the deadline (pivot_jitter:
// one core's bare 1 kHz timer misses 54-424 ticks a minute here, both cores at once 0-80),
// the tick is then late by the grace instead of missed. Pure: the time is passed in, and the
// caller holds one lock from wake() through claim() and from claim() to done().
//
// Behaviour (tests/plant/plant_stage_test.cpp):
//   * restart(first_due): the next tick is due at first_due, without the miss rule (a pause, a
//     change of clock); a claimed tick ends there; tick numbers go on.
//   * wake(Primary) is the due time of the next tick, wake(Backup) that time plus the grace;
//     both name the same tick.
//   * claim(tick, server) is true once per tick, for the first server that asks for it; false
//     for a tick already claimed or already done (that server asks wake() again).
//   * done(now) ends the claimed tick and schedules the next by TickPacer's rule: finished
//     more than one period after the next tick was due is a deadline miss, counted, and the
//     schedule restarts from now (no burst of catch-up ticks).
//   * The ticks each server ran are counted.
#include <chrono>
#include <cstdint>

#include "pivot/plant/tick_pacer.hpp"

namespace pivot {

enum class TickServer { Primary, Backup };

class BackedUpTickSchedule {
 public:
  using TimePoint = TickPacer::TimePoint;
  struct Wake {
    std::uint64_t tick;
    TimePoint at;
  };

  BackedUpTickSchedule(double rate_hz, std::chrono::nanoseconds backup_grace) : pacer_(rate_hz), grace_(backup_grace) {}

  void restart(TimePoint first_due) {
    if (claimed_) ++tick_;
    claimed_ = false;
    pacer_.restart(first_due);
    due_ = first_due;
  }
  Wake wake(TickServer who) const { return {tick_, who == TickServer::Primary ? due_ : due_ + grace_}; }
  bool claim(std::uint64_t tick, TickServer who) {
    if (tick != tick_ || claimed_) return false;
    claimed_ = true;
    ++(who == TickServer::Primary ? by_primary_ : by_backup_);
    return true;
  }
  void done(TimePoint now) {
    claimed_ = false;
    ++tick_;
    due_ = pacer_.next(now);
  }

  std::uint64_t misses() const { return pacer_.misses(); }
  std::uint64_t ticks_by_primary() const { return by_primary_; }
  std::uint64_t ticks_by_backup() const { return by_backup_; }
  std::chrono::nanoseconds period() const { return pacer_.period(); }

 private:
  TickPacer pacer_;
  std::chrono::nanoseconds grace_;
  TimePoint due_{};
  std::uint64_t tick_ = 0;
  bool claimed_ = false;
  std::uint64_t by_primary_ = 0, by_backup_ = 0;
};

}  // namespace pivot
