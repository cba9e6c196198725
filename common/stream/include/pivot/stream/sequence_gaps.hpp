#pragma once
// Samples of a numbered input stream that a stage never received. Every 1 kHz stream carries
// the plant's sensor sample number (SensorState.seq, RobotState.sensor_seq); a reader that
// sees seq jump from n to n + k has lost k - 1 samples: on the wire (a packet the writer's
// keep-last-1 history could no longer repair) or in its own keep-last-1 cache (it took too
// late). ServiceStatus.inputs_lost reports the count, so no loss is silent. Pure; header-only.
//
// Behaviour (tests/stream/sequence_gaps_test.cpp):
//   * The first sample only sets the origin: nothing before it counts as lost.
//   * seq = last + k, k >= 1: k - 1 lost.
//   * seq = last: a repeat (lockstep re-publication), counted apart, not a loss.
//   * last - kLateWindow <= seq < last: a late sample (out of order); it was counted lost
//     when the jump past it was seen, so it is taken back out of the lost count.
//   * seq < last - kLateWindow: the producer started again (a reset or restarted plant);
//     seq becomes the new origin, counted as a restart.
#include <cstdint>

namespace pivot {

class SequenceGaps {
 public:
  static constexpr std::uint64_t kLateWindow = 1000;  // 1 s of a 1 kHz stream

  void add(std::uint64_t seq) {
    ++received_;
    if (!started_) {
      started_ = true;
      last_ = seq;
      return;
    }
    if (seq > last_) {
      lost_ += seq - last_ - 1;
      last_ = seq;
    } else if (seq == last_) {
      ++repeats_;
    } else if (last_ - seq <= kLateWindow) {
      ++late_;
      if (lost_ > 0) --lost_;
    } else {
      ++restarts_;
      last_ = seq;
    }
  }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t received() const { return received_; }
  std::uint64_t repeats() const { return repeats_; }
  std::uint64_t late() const { return late_; }
  std::uint64_t restarts() const { return restarts_; }

 private:
  bool started_ = false;
  std::uint64_t last_ = 0;
  std::uint64_t lost_ = 0, received_ = 0, repeats_ = 0, late_ = 0, restarts_ = 0;
};

}  // namespace pivot
