// JointCommand's liveliness lease (pivot/dds/dds.hpp command_stream_writer): asserted by each
// command written (manual by topic), so a writer that stops writing is not alive to a reader
// within the lease even though its process and participant live on, and no liveliness
// message of its own is sent. An automatic lease (until 2026-12-25) stayed alive while the
// participant lived, by a secured message to every participant of the domain about every 16 ms
// (docs/operations.md "The liveliness lease that cost the standby lane"). Domain 212.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "JointCommand.h"
#include "pivot/dds/authority.hpp"
#include "pivot/dds/dds.hpp"

using namespace pivot;
using namespace std::chrono_literals;

namespace {
std::int32_t alive_writers(const dds::Reader<pivot_msg_JointCommand>& r) {
  dds_liveliness_changed_status_t s{};
  dds_get_liveliness_changed_status(r.get(), &s);
  return static_cast<std::int32_t>(s.alive_count);
}
// Polls until alive_writers(r) == want or `limit` passes; the time it took.
std::chrono::milliseconds until_alive_count(const dds::Reader<pivot_msg_JointCommand>& r, std::int32_t want,
                                            std::chrono::milliseconds limit) {
  const auto t0 = std::chrono::steady_clock::now();
  while (alive_writers(r) != want && std::chrono::steady_clock::now() - t0 < limit) std::this_thread::sleep_for(1ms);
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
}
}  // namespace

TEST(CommandLiveliness, AWriterThatStopsWritingIsNotAliveWithinItsLeaseAndAliveAgainAtItsNextCommand) {
  dds::ensure_loopback_config();
  dds::Participant rp(212), wp(212);
  dds::Topic rt(rp, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Topic wt(wp, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Reader<pivot_msg_JointCommand> reader(rp, rt, dds::qos::command_stream_reader(16));
  constexpr double kLease = 0.05;
  dds::Writer<pivot_msg_JointCommand> writer(wp, wt, dds::qos::command_stream_writer(dds::kPrimaryPartition, kLease));
  for (int i = 0; i < 300 && (writer.matched() == 0 || reader.matched() == 0); ++i) std::this_thread::sleep_for(10ms);
  ASSERT_GT(reader.matched(), 0u);

  pivot_msg_JointCommand c{};
  for (int i = 0; i < 20; ++i) {  // 20 commands 5 ms apart: alive throughout
    c.seq = static_cast<std::uint64_t>(i);
    writer.write(c);
    std::this_thread::sleep_for(5ms);
    EXPECT_EQ(alive_writers(reader), 1) << "command " << i;
  }
  // It stops writing; its participant lives on.
  const auto lost = until_alive_count(reader, 0, 2000ms);
  EXPECT_EQ(alive_writers(reader), 0) << "a writer that has written nothing for " << lost.count()
                                      << " ms is still alive: the lease is kept by something other than its commands";
  EXPECT_LT(lost.count(), 500) << "lease " << kLease * 1e3 << " ms";
  c.seq = 100;
  writer.write(c);
  const auto back = until_alive_count(reader, 1, 1000ms);
  EXPECT_EQ(alive_writers(reader), 1) << "not alive again " << back.count() << " ms after its next command";
  EXPECT_TRUE(reader.take().has_value());
}
