#pragma once
// JointCommand as a plant takes it in: each sample with the writer that wrote it (its
// publication handle) and the rank the transport authenticates for that writer (the partition
// it matched in, pivot/dds/authority.hpp), never a number the writer declares. With listener
// delivery a sample is taken in Cyclone's receive thread as it arrives and stamped with its
// reception time (wall clock, as DDS source stamps); with waitset delivery the service loop
// takes it. The ODE plant's service uses it; a hardware driver's service takes commands the
// same way (docs/hardware.md).
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>

#include "JointCommand.h"
#include "pivot/dds/authority.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/input_pump.hpp"
#include "pivot/dds/writer_count.hpp"
#include "pivot/model/joint_command.hpp"

namespace pivot::dds {

class CommandIntake {
 public:
  // `on_arrival` runs on each arrival (listener delivery: in the receive thread, under lock()).
  // `partitions`: the lanes whose commands it takes (kPrimaryPartition, kStandbyPartition).
  CommandIntake(const Participant& p, InputDelivery delivery, std::function<void()> on_arrival,
                const std::vector<std::string>& partitions = {kPrimaryPartition, kStandbyPartition});
  // Listener delivery: from now on, arrivals run on_arrival.
  void start();
  std::optional<JointCommandSample> take();
  // The number of JointCommand writers matched, when it changed since the last call (logged).
  std::optional<std::uint32_t> writers_changed();
  std::uint32_t writers() const { return writers_.writers(); }
  std::uint64_t taken() const { return taken_; }
  std::uint64_t rejected() const;  // samples the reader refused (resource limits)
  std::unique_lock<std::mutex> lock() { return pump_.lock(); }
  void pump(std::chrono::nanoseconds for_at_most) { pump_.pump(for_at_most); }
  void wait(std::chrono::nanoseconds at_most) { reader_.wait(at_most); }

 private:
  InputDelivery delivery_;
  Topic topic_;
  Reader<pivot_msg_JointCommand> reader_;
  WriterCount writers_;
  WriterPartitions partitions_;
  std::uint64_t taken_ = 0;
  InputPump pump_;  // last: destroyed first, so no listener runs on the members above
};

}  // namespace pivot::dds
