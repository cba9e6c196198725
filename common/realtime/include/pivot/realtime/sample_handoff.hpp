#pragma once
// A thread of its own that hands every value posted to a sink, in order: the poster (e.g. the
// plant's tick, at a high SCHED_FIFO priority on its core) pays for a copy, the sink's work
// (e.g. a second DDS write) runs on the handoff's core instead. Every value, not the newest: a
// standby controller lane fed through it must see the very samples the primary sees, or its
// answers drift from the primary's (its QP runs every few samples it has taken). The queue is
// bounded (`capacity`, allocated once): a value posted to a full queue pushes out the oldest
// waiting one, counted (dropped), so a stalled sink never holds up the poster or grows memory.
//
// How the thread learns of a value (HandoffPacing): woken, post() wakes it, a system call and,
// with the thread on another core, an interrupt sent, both paid by the poster; paced, for a
// producer with a period (the plant's 1 kHz tick), the thread looks for the next value when it
// is due, a period after the last one was posted, then every `poll` until it comes, and the
// poster pays for no wake-up. A paced thread that has seen nothing for `park_after` (a paused
// producer) sleeps until the next post() wakes it.
#include <pthread.h>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pivot/realtime/cpu_placement.hpp"

namespace pivot {

struct HandoffPacing {
  std::chrono::nanoseconds period{0};                                 // zero: woken by every post
  std::chrono::nanoseconds poll{std::chrono::microseconds(20)};       // paced: look again this often once due
  std::chrono::nanoseconds park_after{std::chrono::milliseconds(5)};  // paced: nothing this long after due: sleep until a post
};

template <class T>
class SampleHandoff {
 public:
  using Sink = std::function<void(const T&)>;
  using Clock = std::chrono::steady_clock;

  // Starts the thread; it applies `placement` to itself (pivot/realtime/cpu_placement.hpp) and
  // is named `thread_name` (at most 15 characters are kept). Returns once the thread is placed.
  SampleHandoff(Sink sink, const CpuPlacement& placement, const std::string& thread_name, HandoffPacing pacing = {},
                std::size_t capacity = 64)
      : sink_(std::move(sink)), pacing_(pacing), ring_(capacity < 1 ? 1 : capacity), posted_at_(Clock::now()) {
    thread_ = std::thread([this, placement, thread_name] { run(placement, thread_name); });
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [this] { return placed_; });
  }
  SampleHandoff(const SampleHandoff&) = delete;
  SampleHandoff& operator=(const SampleHandoff&) = delete;
  // Stops the thread after the value it is handing over, if any; values still waiting are left
  // out (counted as dropped).
  ~SampleHandoff() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  // Never waits for the sink: at most the queue's lock, held by the thread only to take a copy;
  // paced, no system call unless the thread is parked.
  void post(const T& value) {
    bool wake;
    {
      std::lock_guard lock(mutex_);
      if (count_ == ring_.size()) {  // full: the oldest waiting value makes room
        head_ = (head_ + 1) % ring_.size();
        --count_;
        ++dropped_;
      }
      ring_[(head_ + count_) % ring_.size()] = value;
      ++count_;
      ++posted_;
      posted_at_ = Clock::now();
      wake = pacing_.period.count() == 0 || parked_;
      if (wake && waiting_) ++wakes_;
    }
    if (wake) cv_.notify_one();
  }

  // What applying the placement did (logged by the owner).
  const PlacementOutcome& placement() const { return placement_; }
  std::uint64_t posted() const { return counted(posted_); }
  std::uint64_t delivered() const { return counted(delivered_); }
  // Values pushed out of a full queue, or left waiting at the stop.
  std::uint64_t dropped() const { return counted(dropped_); }
  // Posts that found the thread asleep and woke it (paced: only after it parked).
  std::uint64_t wakes() const { return counted(wakes_); }

 private:
  void run(const CpuPlacement& placement, const std::string& thread_name) {
    pthread_setname_np(pthread_self(), thread_name.substr(0, 15).c_str());
    PlacementOutcome o = apply_cpu_placement(placement);
    {
      std::lock_guard lock(mutex_);
      placement_ = std::move(o);
      placed_ = true;
    }
    cv_.notify_all();
    T value{};
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        wait_for_value(lock);
        if (stop_) {
          dropped_ += count_;
          count_ = 0;
          return;
        }
        value = ring_[head_];
        head_ = (head_ + 1) % ring_.size();
        --count_;
      }
      sink_(value);
      std::lock_guard lock(mutex_);
      ++delivered_;
    }
  }
  void wait_for_value(std::unique_lock<std::mutex>& lock) {
    const auto ready = [this] { return stop_ || count_ > 0; };
    if (pacing_.period.count() > 0) {
      const Clock::time_point due = posted_at_ + pacing_.period, park = due + pacing_.park_after;
      while (!ready()) {
        const Clock::time_point now = Clock::now();
        if (now >= park) break;
        lock.unlock();
        std::this_thread::sleep_until(now < due ? due : now + pacing_.poll);
        lock.lock();
      }
      if (ready()) return;
      parked_ = true;
    }
    waiting_ = true;
    cv_.wait(lock, ready);
    waiting_ = parked_ = false;
  }
  std::uint64_t counted(const std::uint64_t& n) const {
    std::lock_guard lock(mutex_);
    return n;
  }

  Sink sink_;
  const HandoffPacing pacing_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> ring_;  // the queue: count_ values from head_
  std::size_t head_ = 0, count_ = 0;
  Clock::time_point posted_at_;  // of the newest value
  bool placed_ = false, stop_ = false, parked_ = false, waiting_ = false;
  PlacementOutcome placement_;
  std::uint64_t posted_ = 0, delivered_ = 0, dropped_ = 0, wakes_ = 0;
  std::thread thread_;  // started in the constructor, once the members above exist
};

}  // namespace pivot
