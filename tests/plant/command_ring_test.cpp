// The plant's second intake: the shared-memory ring (pivot/plant/command_ring.hpp) and the
// drop of the second copy of a command (pivot/plant/intake_duplicates.hpp), case by case.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

#include "pivot/plant/command_ring.hpp"
#include "pivot/plant/intake_duplicates.hpp"

using namespace pivot;

namespace {
JointCommandSample command(std::uint64_t seq) {
  JointCommandSample c;
  c.seq = seq, c.sensor_seq = 1000 + seq, c.stamp_ns = 7, c.received_ns = 9;
  c.mode = CommandMode::Torque, c.raw_mode = 0;
  c.torque = JointVector::LinSpaced(-2.5, 2.5) * static_cast<double>(seq);
  c.sender = "mpc-b";
  c.writer = 0xabcdef0123ull, c.writer_rank = 1;
  return c;
}
}  // namespace

TEST(CommandRing, ARecordComesBackAsItWent) {
  JointCommandSample c = command(3);
  c.impact_torque = JointVector::Constant(4.5);
  c.damping_gain = 2;
  const JointCommandSample r = from_record(to_record(c));
  EXPECT_EQ(r.seq, c.seq);
  EXPECT_EQ(r.sensor_seq, c.sensor_seq);
  EXPECT_EQ(r.stamp_ns, c.stamp_ns);
  EXPECT_EQ(r.received_ns, c.received_ns);
  EXPECT_EQ(r.mode, c.mode);
  EXPECT_EQ(r.torque, c.torque);
  ASSERT_TRUE(r.impact_torque);
  EXPECT_EQ(*r.impact_torque, *c.impact_torque);
  EXPECT_EQ(r.damping_gain, 2);
  EXPECT_EQ(r.sender, "mpc-b");
  EXPECT_EQ(r.writer, c.writer);
  EXPECT_EQ(r.writer_rank, 1);
  EXPECT_FALSE(from_record(to_record(command(1))).impact_torque);
}

TEST(CommandRing, BytesFromTheOtherProcessAreBounded) {
  CommandRecord r = to_record(command(1));
  std::memset(r.sender, 'x', sizeof r.sender);  // no terminating NUL
  r.mode = 77;
  const JointCommandSample c = from_record(r);
  EXPECT_EQ(c.sender.size(), CommandRecord::kSenderBytes);
  EXPECT_EQ(c.mode, CommandMode::Unknown) << "a mode outside the enum: Unknown, which the arbiter refuses";
  JointCommandSample longname = command(1);
  longname.sender = std::string(200, 'y');
  EXPECT_EQ(from_record(to_record(longname)).sender.size(), CommandRecord::kSenderBytes - 1);
}

TEST(CommandRing, FirstInFirstOutAcrossTheWrapAndAFullRingDropsAndCounts) {
  CommandRing ring = CommandRing::create(4);
  EXPECT_FALSE(ring.pop());
  std::uint64_t next = 0, expect = 0;
  for (int round = 0; round < 5; ++round) {
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(ring.push(command(next++)));
    for (int k = 0; k < 3; ++k) {
      const auto c = ring.pop();
      ASSERT_TRUE(c);
      EXPECT_EQ(c->seq, expect++);
    }
  }
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(ring.push(command(next++)));
  EXPECT_FALSE(ring.push(command(next++))) << "full: dropped";
  EXPECT_EQ(ring.dropped(), 1u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(ring.pop()->seq, expect++);
  EXPECT_FALSE(ring.pop());
  EXPECT_THROW(CommandRing::create(0), std::invalid_argument);
  EXPECT_THROW(CommandRing::create(CommandRing::kMaxCapacity + 1), std::invalid_argument);
}

TEST(CommandRing, AnotherProcessFillsWhatThisOneTakes) {
  CommandRing ring = CommandRing::create(64);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the relay's side: attach to the inherited file, push 50, beat
    try {
      CommandRing theirs = CommandRing::attach(ring.fd());
      for (std::uint64_t k = 0; k < 50; ++k) theirs.push(command(k));
      theirs.beat(12345);
      _exit(0);
    } catch (...) {
      _exit(2);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(ring.heartbeat_ns(), 12345);
  EXPECT_EQ(ring.pushed(), 50u);
  for (std::uint64_t k = 0; k < 50; ++k) {
    const auto c = ring.pop();
    ASSERT_TRUE(c);
    EXPECT_EQ(c->seq, k);
    EXPECT_EQ(c->torque, command(k).torque);
  }
  EXPECT_FALSE(ring.pop());
}

TEST(CommandRing, AFileThatIsNotARingIsRefused) {
  const int fd = memfd_create("not-a-ring", 0);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(ftruncate(fd, 4096), 0);
  EXPECT_THROW(CommandRing::attach(fd), std::runtime_error);  // zeros: no magic
  const int tiny = memfd_create("tiny", 0);
  EXPECT_THROW(CommandRing::attach(tiny), std::runtime_error);
  EXPECT_THROW(CommandRing::attach(-1), std::runtime_error);
}

TEST(IntakeDuplicates, TheSecondCopyOfACommandIsDroppedWhicheverIntakeBringsItFirst) {
  IntakeDuplicates d;
  EXPECT_TRUE(d.pass(1, 100, Intake::Own));
  EXPECT_FALSE(d.pass(1, 100, Intake::Second));
  EXPECT_TRUE(d.pass(1, 101, Intake::Second)) << "the relay first this time";
  EXPECT_FALSE(d.pass(1, 101, Intake::Own));
  EXPECT_EQ(d.duplicates(), 2u);
  EXPECT_EQ(d.second_passed(), 1u);
  // An older one arriving late through the other intake is a second copy too.
  EXPECT_TRUE(d.pass(1, 105, Intake::Own));
  EXPECT_FALSE(d.pass(1, 104, Intake::Second));
  // Writers are apart.
  EXPECT_TRUE(d.pass(2, 100, Intake::Second));
  EXPECT_TRUE(d.pass(1, 106, Intake::Own));
}

TEST(IntakeDuplicates, OneIntakeAloneIsNeverFiltered) {
  IntakeDuplicates d;
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(d.pass(7, 0, Intake::Own)) << "a writer repeating its number on one path: the arbiter's to judge";
  EXPECT_TRUE(d.pass(7, 3, Intake::Own));
  EXPECT_TRUE(d.pass(7, 2, Intake::Own));
  EXPECT_EQ(d.duplicates(), 0u);
}

TEST(IntakeDuplicates, BeyondMaxWritersAllAreForgotten) {
  IntakeDuplicates d(2);
  EXPECT_TRUE(d.pass(1, 10, Intake::Own));
  EXPECT_TRUE(d.pass(2, 10, Intake::Own));
  EXPECT_TRUE(d.pass(3, 10, Intake::Own));     // forgets 1 and 2
  EXPECT_TRUE(d.pass(1, 10, Intake::Second));  // one duplicate let through, at worst
  EXPECT_FALSE(d.pass(1, 10, Intake::Own));
}
