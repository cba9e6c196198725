// The pieces of issue 11's latency work that decide something, case by case: the service
// section's delivery and placement keys, CPU placement's skip-and-say rule, the per-hop table
// (pivot::HopTiming), and dds::InputPump delivering in a listener or after a waitset wait.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>

#include "SensorState.h"
#include "pivot/config/service_section.hpp"
#include "pivot/dds/input_pump.hpp"
#include "pivot/realtime/cpu_placement.hpp"
#include "pivot/realtime/idle_poller.hpp"
#include "pivot/latency/hop_timing.hpp"

using namespace pivot;

namespace {
ServiceSection section(const std::string& yaml) { return load_service_section(YamlReader::from_string(yaml, "test.yaml"), "svc"); }
}  // namespace

TEST(ServiceSection, DeliveryAndPlacementDefaultsAndKeys) {
  unsetenv("PIVOT_DELIVERY");
  unsetenv("PIVOT_PLACEMENT");
  const ServiceSection d = section("service: {name: a}");
  EXPECT_EQ(d.delivery, InputDelivery::Listener);
  EXPECT_TRUE(d.placement.cpus.empty());
  EXPECT_EQ(d.placement.fifo_priority, 0);
  EXPECT_FALSE(d.placement.lock_memory);
  const ServiceSection s = section("service: {delivery: waitset, cpus: \"0,1\", fifo_priority: 70, lock_memory: true}");
  EXPECT_EQ(s.delivery, InputDelivery::Waitset);
  EXPECT_EQ(s.placement.cpus, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.placement.fifo_priority, 70);
  EXPECT_TRUE(s.placement.lock_memory);
}

TEST(ServiceSection, BadDeliveryOrPlacementIsAConfigErrorNamingTheKey) {
  unsetenv("PIVOT_DELIVERY");
  for (const char* bad : {"service: {delivery: polling}", "service: {cpus: \"one\"}", "service: {cpus: \"0,,1\"}",
                          "service: {fifo_priority: 99}", "service: {fifo_priority: -1}"}) {
    try {
      section(bad);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(ServiceSection, EnvironmentOverridesForLeverRuns) {
  setenv("PIVOT_DELIVERY", "waitset", 1);
  setenv("PIVOT_PLACEMENT", "off", 1);
  const ServiceSection s = section("service: {delivery: listener, cpus: \"1\", fifo_priority: 70, lock_memory: true}");
  EXPECT_EQ(s.delivery, InputDelivery::Waitset);
  EXPECT_TRUE(s.placement.cpus.empty());
  EXPECT_EQ(s.placement.fifo_priority, 0);
  EXPECT_FALSE(s.placement.lock_memory);
  setenv("PIVOT_DELIVERY", "bogus", 1);
  EXPECT_THROW(section("service: {}"), std::invalid_argument);
  unsetenv("PIVOT_DELIVERY");
  unsetenv("PIVOT_PLACEMENT");
}

TEST(CpuPlacement, NothingAskedNothingDone) {
  const PlacementOutcome o = apply_cpu_placement(CpuPlacement{});
  EXPECT_TRUE(o.applied.empty());
  EXPECT_TRUE(o.skipped.empty());
}

TEST(CpuPlacement, EachLeverIsAppliedOrSaidSkippedNeverBoth) {
  // Run in a thread so the test process keeps its own scheduling. Whatever the machine
  // permits, each of the three levers is reported exactly once.
  PlacementOutcome o;
  CpuPlacement asked;
  asked.cpus = {0};
  asked.fifo_priority = 10;
  std::thread([&] { o = apply_cpu_placement(asked); }).join();
  EXPECT_EQ(o.applied.size() + o.skipped.size(), 2u);
  PlacementOutcome bad;
  CpuPlacement no_such_core;
  no_such_core.cpus = {1023};
  std::thread([&] { bad = apply_cpu_placement(no_such_core); }).join();
  ASSERT_EQ(bad.skipped.size(), 1u);
  EXPECT_NE(bad.skipped[0].find("1023"), std::string::npos);
  EXPECT_TRUE(bad.applied.empty());
}

TEST(CpuPlacement, ThreadsFoundByNameAreRaisedOrSaidSkipped) {
  // A thread named like one of Cyclone's, waiting until the test is done with it.
  std::mutex m;
  std::condition_variable cv;
  bool named = false, done = false;
  int policy_seen = -1;
  std::thread t([&] {
    pthread_setname_np(pthread_self(), "pvtestrecv");
    std::unique_lock<std::mutex> l(m);
    named = true;
    cv.notify_all();
    cv.wait(l, [&] { return done; });
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy_seen, &sp);
  });
  {
    std::unique_lock<std::mutex> l(m);
    cv.wait(l, [&] { return named; });
  }
  const PlacementOutcome o = set_thread_priority({"pvtestrecv"}, 10);
  ASSERT_EQ(o.applied.size() + o.skipped.size(), 1u);  // exactly that thread, applied or said why not
  {
    std::lock_guard<std::mutex> l(m);
    done = true;
  }
  cv.notify_all();
  t.join();
  EXPECT_EQ(o.threads_found, 1u);
  if (!o.applied.empty()) {
    EXPECT_NE(o.applied[0].find("pvtestrecv"), std::string::npos);
    EXPECT_EQ(policy_seen, SCHED_FIFO);
  } else {
    EXPECT_NE(o.skipped[0].find("not permitted"), std::string::npos);
  }
  const PlacementOutcome none = set_thread_priority({"no-such-thread"}, 10);
  EXPECT_EQ(none.threads_found, 0u);
  ASSERT_EQ(none.skipped.size(), 1u);
  EXPECT_NE(none.skipped[0].find("no thread named no-such-thread"), std::string::npos);
}

namespace {
// A parked thread with a name; its scheduling policy read from outside.
struct NamedThread {
  explicit NamedThread(const char* name) {
    t = std::thread([this, name] {
      pthread_setname_np(pthread_self(), name);
      std::unique_lock<std::mutex> l(m);
      tid = gettid();
      named = true;
      cv.notify_all();
      cv.wait(l, [&] { return done; });
    });
    std::unique_lock<std::mutex> l(m);
    cv.wait(l, [&] { return named; });
  }
  ~NamedThread() {
    {
      std::lock_guard<std::mutex> l(m);
      done = true;
    }
    cv.notify_all();
    t.join();
  }
  int policy() const { return sched_getscheduler(tid); }  // the kernel's (glibc caches pthread_getschedparam)
  std::mutex m;
  std::condition_variable cv;
  bool named = false, done = false;
  pid_t tid = 0;
  std::thread t;
};
void every_thread_back_to_normal() {
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    sched_param sp{};
    sched_setscheduler(static_cast<pid_t>(std::stol(task.path().filename().string())), SCHED_OTHER, &sp);
  }
}
}  // namespace

// DDS Security's handshake thread ("fsm") is not raised with the rest of a service's threads,
// and one that inherited SCHED_FIFO is put back (docs/operations.md "Handshakes at the stages'
// priority").
TEST(CpuPlacement, TheSecurityHandshakeThreadStaysAtTheNormalScheduler) {
  EXPECT_TRUE(stays_at_normal_scheduler("fsm"));
  EXPECT_FALSE(stays_at_normal_scheduler("recvUC"));
  EXPECT_FALSE(stays_at_normal_scheduler("tev"));
  NamedThread fsm("fsm"), work("pvtestwork");
  CpuPlacement p;
  p.fifo_priority = 10;
  const PlacementOutcome o = enter_fifo(p);
  const bool permitted = o.skipped.empty();
  const int fsm_policy = fsm.policy(), work_policy = work.policy();
  const PlacementOutcome raised = set_thread_priority({"fsm"}, 10);  // as if inherited from a SCHED_FIFO creator
  const int fsm_raised = fsm.policy();
  const PlacementOutcome back = keep_off_fifo();
  const int fsm_back = fsm.policy();
  every_thread_back_to_normal();  // this test process at the normal scheduler again
  EXPECT_EQ(fsm_policy, SCHED_OTHER);
  if (!permitted) GTEST_SKIP() << "SCHED_FIFO not permitted here: " << o.skipped[0];
  EXPECT_EQ(work_policy, SCHED_FIFO);
  ASSERT_EQ(fsm_raised, SCHED_FIFO) << (raised.skipped.empty() ? "" : raised.skipped[0]);
  EXPECT_EQ(fsm_back, SCHED_OTHER);
  ASSERT_EQ(back.applied.size(), 1u);
  EXPECT_NE(back.applied[0].find("fsm"), std::string::npos);
  HandshakeThreadWatch watch;  // a heartbeat's look: until it has seen one, then no more
  EXPECT_EQ(watch.check().threads_found, 1u);
  EXPECT_TRUE(watch.seen());
  EXPECT_EQ(watch.check().threads_found, 0u);
  const PlacementOutcome again = keep_off_fifo();
  EXPECT_EQ(again.threads_found, 1u);  // seen, and nothing left to move
  EXPECT_TRUE(again.applied.empty());
}

TEST(ServiceSection, TheReceiveThreadsPriorityAndItsOverride) {
  const char* placement = std::getenv("PIVOT_PLACEMENT");  // the test environment may set it
  const std::string saved = placement ? placement : "";
  unsetenv("PIVOT_PLACEMENT");
  EXPECT_EQ(section("service: {receive_fifo_priority: 86}").placement.receive_fifo_priority, 86);
  EXPECT_EQ(section("service: {fifo_priority: 80}").placement.receive_fifo_priority, 0);
  EXPECT_THROW(section("service: {receive_fifo_priority: 99}"), std::exception);
  setenv("PIVOT_RECEIVE_FIFO", "0", 1);
  EXPECT_EQ(section("service: {receive_fifo_priority: 86}").placement.receive_fifo_priority, 0);
  setenv("PIVOT_RECEIVE_FIFO", "120", 1);
  EXPECT_THROW(section("service: {receive_fifo_priority: 86}"), std::exception);
  unsetenv("PIVOT_RECEIVE_FIFO");
  if (placement) setenv("PIVOT_PLACEMENT", saved.c_str(), 1);
}

TEST(HopTiming, EachRowFromTheStampsOfOneSample) {
  HopTiming h;
  // SensorState sent at 0; estimator took it at 30 us, sent at 33; planner took at 60, sent
  // at 61; MPC complete at 90, sent at 97; command received by the plant at 110 and by the
  // monitor at 120 (ns below).
  h.sensor(7, 0);
  h.state(7, 30'000, 33'000);
  h.reference(7, 60'000, 61'000);
  const HopTiming::EndToEndUs e2e = h.command(7, 90'000, 97'000, 120'000);
  ASSERT_TRUE(e2e.at_monitor);
  EXPECT_NEAR(*e2e.at_monitor, 120.0, 1e-9);
  EXPECT_FALSE(e2e.at_plant);  // the plant's receipt is not in yet
  EXPECT_EQ(h.row(HopTiming::EndToEnd).count(), 0u);
  const auto at_plant = h.plant_received(7, 110'000);
  ASSERT_TRUE(at_plant);
  EXPECT_NEAR(*at_plant, 110.0, 1e-9);
  EXPECT_FALSE(h.plant_received(7, 115'000));  // a second receipt of the same sample: ignored
  auto p50 = [&](HopTiming::Row r) { return h.row(r).percentile(50); };
  EXPECT_NEAR(p50(HopTiming::PlantToEstimator), 30, 0.5);
  EXPECT_NEAR(p50(HopTiming::EstimatorCompute), 3, 0.05);
  EXPECT_NEAR(p50(HopTiming::EstimatorToPlanner), 27, 0.5);
  EXPECT_NEAR(p50(HopTiming::PlannerCompute), 1, 0.02);
  EXPECT_NEAR(p50(HopTiming::MpcInputs), 57, 1);
  EXPECT_NEAR(p50(HopTiming::MpcCompute), 7, 0.1);
  EXPECT_NEAR(p50(HopTiming::MpcToPlant), 13, 0.2);
  EXPECT_NEAR(p50(HopTiming::EndToEnd), 110, 2);
  EXPECT_EQ(h.row(HopTiming::EndToEnd).count(), 1u);
  EXPECT_NEAR(p50(HopTiming::MpcToMonitor), 23, 0.5);
  EXPECT_NEAR(p50(HopTiming::EndToEndMonitor), 120, 2);
}

TEST(HopTiming, ThePlantsReceiptMayComeBeforeTheObserversCopyOfTheCommand) {
  HopTiming h;
  h.sensor(3, 1'000'000);
  EXPECT_FALSE(h.plant_received(3, 1'200'000));  // the command's send stamp is not in yet
  EXPECT_EQ(h.row(HopTiming::MpcToPlant).count(), 0u);
  const HopTiming::EndToEndUs e2e = h.command(3, 1'100'000, 1'150'000, 1'400'000);
  ASSERT_TRUE(e2e.at_plant);
  EXPECT_NEAR(*e2e.at_plant, 200.0, 1e-9);
  EXPECT_NEAR(h.row(HopTiming::MpcToPlant).percentile(50), 50, 1);
  EXPECT_NEAR(h.row(HopTiming::EndToEnd).percentile(50), 200, 3);
  EXPECT_NEAR(h.row(HopTiming::EndToEndMonitor).percentile(50), 400, 5);
}

TEST(HopTiming, OnlyTheFirstAnswerCountsAndMemoryIsBounded) {
  HopTiming h(100);
  h.sensor(1, 0);
  EXPECT_TRUE(h.command(1, 0, 10'000, 20'000).at_monitor);
  EXPECT_FALSE(h.command(1, 0, 11'000, 30'000).at_monitor);  // the standby's answer
  EXPECT_EQ(h.row(HopTiming::EndToEndMonitor).count(), 1u);
  EXPECT_FALSE(h.command(2, 0, 1, 2).at_monitor);  // its sensor sample was never seen: no end-to-end figure
  for (std::uint64_t s = 3; s < 10'000; ++s) h.sensor(s, 0);
  EXPECT_LE(h.samples_held(), 102u);
}

namespace {
// Two participants on one domain: a writer, and a reader fed through an InputPump.
struct PumpFixture {
  explicit PumpFixture(int domain)
      : p(domain),
        topic(p, &pivot_msg_SensorState_desc, "PumpTest", dds::qos::stream()),
        reader(p, topic, dds::qos::stream_history(64)),
        wp(domain),
        wtopic(wp, &pivot_msg_SensorState_desc, "PumpTest", dds::qos::stream()),
        writer(wp, wtopic, dds::qos::stream()) {}
  bool matched() {
    for (int i = 0; i < 200 && (writer.matched() == 0 || reader.matched() == 0); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return writer.matched() > 0;
  }
  void write(std::uint64_t seq) {
    pivot_msg_SensorState m{};
    m.seq = seq;
    writer.write(m);
  }
  dds::Participant p;
  dds::Topic topic;
  dds::Reader<pivot_msg_SensorState> reader;
  dds::Participant wp;
  dds::Topic wtopic;
  dds::Writer<pivot_msg_SensorState> writer;
};
}  // namespace

TEST(InputPump, ListenerRunsTheHandlerInTheReceiveThreadWithoutThePump) {
  dds::ensure_loopback_config();
  PumpFixture f(147);
  std::atomic<int> taken{0};
  std::thread::id handler_thread;
  dds::InputPump pump(f.p, InputDelivery::Listener, [&] {
    handler_thread = std::this_thread::get_id();
    while (f.reader.take()) ++taken;
  });
  pump.attach(f.reader);
  ASSERT_TRUE(f.matched());
  // Written from another thread (in one process Cyclone delivers in the writer's thread; across
  // processes in its receive thread): the handler never runs in this test's own thread.
  std::thread([&] {
    for (std::uint64_t s = 1; s <= 20; ++s) f.write(s);
  }).join();
  for (int i = 0; i < 200 && taken < 20; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // pump() never called
  EXPECT_EQ(taken.load(), 20);
  const auto lock = pump.lock();
  EXPECT_NE(handler_thread, std::this_thread::get_id());
}

TEST(InputPump, WaitsetRunsTheHandlerInTheCallersPump) {
  dds::ensure_loopback_config();
  PumpFixture f(148);
  int taken = 0;
  std::thread::id handler_thread;
  dds::InputPump pump(f.p, InputDelivery::Waitset, [&] {
    handler_thread = std::this_thread::get_id();
    while (f.reader.take()) ++taken;
  });
  pump.attach(f.reader);
  ASSERT_TRUE(f.matched());
  for (std::uint64_t s = 1; s <= 20; ++s) f.write(s);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(taken, 0);  // nothing until the loop pumps
  for (int i = 0; i < 50 && taken < 20; ++i) pump.pump(std::chrono::milliseconds(20));
  EXPECT_EQ(taken, 20);
  EXPECT_EQ(handler_thread, std::this_thread::get_id());
}

TEST(IdlePoller, SpinsOnEachCoreAndStopsWhenDestroyed) {
  std::uint64_t spins = 0;
  {
    IdlePoller poll({0});
    EXPECT_EQ(poll.spinners(), 1u);
    EXPECT_TRUE(poll.problems().empty());
    for (int i = 0; i < 200 && poll.spins() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    spins = poll.spins();
  }  // joined here: the test would hang otherwise
  EXPECT_GT(spins, 0u);
  IdlePoller bad({4096});
  ASSERT_EQ(bad.problems().size(), 1u);
  EXPECT_NE(bad.problems()[0].find("4096"), std::string::npos);
}
