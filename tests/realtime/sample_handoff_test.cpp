// pivot::SampleHandoff: every value reaches the sink, in order, from the handoff's own thread;
// a sink stalled past the queue's capacity loses the oldest values, counted; the poster never
// waits for the sink.
#include "pivot/realtime/sample_handoff.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

using namespace std::chrono_literals;

namespace {

// Waits up to 5 s for a condition the handoff's thread makes true.
template <class F>
bool eventually(F f) {
  for (int i = 0; i < 5000; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return f();
}

}  // namespace

TEST(SampleHandoff, EveryValueReachesASinkThatKeepsUp) {
  std::mutex m;
  std::vector<int> seen;
  pivot::SampleHandoff<int> h(
      [&](const int& v) {
        std::lock_guard lock(m);
        seen.push_back(v);
      },
      {}, "handoff-test");
  for (int i = 1; i <= 50; ++i) {
    h.post(i);
    ASSERT_TRUE(eventually([&] { return h.delivered() == static_cast<std::uint64_t>(i); })) << "value " << i;
  }
  EXPECT_EQ(h.posted(), 50u);
  EXPECT_EQ(h.dropped(), 0u);
  std::lock_guard lock(m);
  ASSERT_EQ(seen.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(seen[i], i + 1);
}

TEST(SampleHandoff, ASlowSinkGetsEveryValueInOrderAndAFullQueueDropsTheOldest) {
  std::atomic<bool> release{false};
  std::atomic<int> in_sink{0};
  std::mutex m;
  std::vector<int> seen;
  pivot::SampleHandoff<int> h(
      [&](const int& v) {
        ++in_sink;
        while (!release) std::this_thread::sleep_for(1ms);
        std::lock_guard lock(m);
        seen.push_back(v);
      },
      {}, "handoff-test", {}, 4);
  h.post(1);
  ASSERT_TRUE(eventually([&] { return in_sink == 1; }));  // the thread holds 1 in the sink
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 2; i <= 5; ++i) h.post(i);  // 2..5 wait: the queue holds 4
  EXPECT_EQ(h.dropped(), 0u);
  for (int i = 6; i <= 10; ++i) h.post(i);  // each pushes out the oldest waiting: 2..6
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s) << "post waited for the sink";
  EXPECT_EQ(h.dropped(), 5u);
  release = true;
  ASSERT_TRUE(eventually([&] { return h.delivered() == 5; }));
  EXPECT_EQ(h.posted(), 10u);
  std::lock_guard lock(m);
  EXPECT_EQ(seen, (std::vector<int>{1, 7, 8, 9, 10}));
}

TEST(SampleHandoff, StoppingLeavesOutAndCountsAValueNotYetTaken) {
  std::atomic<bool> release{false};
  std::atomic<int> in_sink{0};
  std::thread releaser;
  {
    pivot::SampleHandoff<int> h(
        [&](const int&) {
          ++in_sink;
          while (!release) std::this_thread::sleep_for(1ms);
        },
        {}, "handoff-test");
    h.post(1);
    ASSERT_TRUE(eventually([&] { return in_sink == 1; }));
    h.post(2);
    releaser = std::thread([&] {
      std::this_thread::sleep_for(20ms);
      release = true;
    });
    EXPECT_EQ(h.dropped(), 0u);
    // The destructor runs here: it waits for the sink's 1, and leaves 2 out.
  }
  releaser.join();
  EXPECT_EQ(in_sink, 1) << "a value posted before the stop was handed over after it";
}

TEST(SampleHandoff, ThePlacementIsAppliedToTheHandoffsThreadAndReported) {
  pivot::CpuPlacement p;
  p.cpus = {0};
  std::atomic<int> cpu{-1};
  pivot::SampleHandoff<int> h([&](const int&) { cpu = sched_getcpu(); }, p, "handoff-test");
  ASSERT_FALSE(h.placement().applied.empty()) << "pinning to core 0 is always permitted";
  EXPECT_EQ(h.placement().applied.front(), "pinned to cores 0");
  h.post(1);
  ASSERT_TRUE(eventually([&] { return h.delivered() == 1; }));
  EXPECT_EQ(cpu, 0);
}

// Paced (a producer with a period): the thread looks for each value when it is due, the poster
// pays for no wake-up while values come on time; a paused producer's next value wakes it.
TEST(SampleHandoff, PacedTheThreadFindsEachValueAndOnlyAPauseCostsThePosterAWakeUp) {
  std::atomic<int> last{0}, out_of_order{0};
  pivot::HandoffPacing pacing;
  pacing.period = 1ms;
  pivot::SampleHandoff<int> h(
      [&](const int& v) {
        if (v != last + 1) ++out_of_order;
        last = v;
      },
      {}, "handoff-test", pacing);
  std::this_thread::sleep_for(20ms);  // nothing posted: parked
  auto next = std::chrono::steady_clock::now();
  for (int i = 1; i <= 200; ++i) {
    h.post(i);
    next += 1ms;
    std::this_thread::sleep_until(next);
  }
  ASSERT_TRUE(eventually([&] { return last == 200; }));
  EXPECT_EQ(h.posted(), 200u);
  EXPECT_EQ(h.delivered(), 200u) << "every value";
  EXPECT_EQ(out_of_order, 0) << "in order";
  EXPECT_EQ(h.dropped(), 0u);
  // The first post woke the parked thread; the others were found by it. A stall of this test
  // process of more than park_after (5 ms) would cost one more: allow a few, not one per post.
  EXPECT_GE(h.wakes(), 1u);
  EXPECT_LE(h.wakes(), 5u) << "the poster woke the paced thread " << h.wakes() << " times in 200 posts";
  std::printf("[ measured ] paced: %llu of 200 delivered, %llu wake-ups paid by the poster\n",
              static_cast<unsigned long long>(h.delivered()), static_cast<unsigned long long>(h.wakes()));
  const std::uint64_t wakes = h.wakes();
  std::this_thread::sleep_for(30ms);  // the producer pauses: the thread parks
  const auto t0 = std::chrono::steady_clock::now();
  h.post(201);
  ASSERT_TRUE(eventually([&] { return last == 201; }));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  EXPECT_EQ(h.wakes(), wakes + 1) << "a value after a pause wakes the parked thread";
}

TEST(SampleHandoff, WokenEveryPostToASleepingThreadIsAWakeUp) {
  std::atomic<int> last{0};
  pivot::SampleHandoff<int> h([&](const int& v) { last = v; }, {}, "handoff-test");
  for (int i = 1; i <= 20; ++i) {
    std::this_thread::sleep_for(2ms);  // the thread is back asleep
    h.post(i);
    ASSERT_TRUE(eventually([&] { return last == i; }));
  }
  EXPECT_GE(h.wakes(), 15u) << "of 20 posts to a sleeping thread";
}
