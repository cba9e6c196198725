#pragma once
// Which foot carries the robot, from the feet's contact (docs/hardware.md: the stance switches
// when the swing foot, having left the ground since the last switch, reports contact above the
// touchdown force, the stance having lasted at least min_stance samples). Each switch is an
// impact: the step index counts them.
#include <cstdint>

namespace pivot::mujoco {

class StanceTracker {
 public:
  explicit StanceTracker(double touchdown_force_n = 30.0, unsigned min_stance_samples = 120)
      : touchdown_force_(touchdown_force_n), min_stance_(min_stance_samples) {}
  // index 0: right, 1: left.
  void reset(int stance) {
    stance_ = stance;
    step_index_ = 0;
    swing_left_ground_ = false;
    samples_ = 0;
  }
  // One sample of both feet; true if it is the first sample of a new stance.
  bool update(const bool contact[2], const double normal_force[2]) {
    const int swing = 1 - stance_;
    if (!contact[swing]) swing_left_ground_ = true;
    ++samples_;
    if (!swing_left_ground_ || samples_ <= min_stance_ || !contact[swing] || normal_force[swing] < touchdown_force_) return false;
    stance_ = swing;
    ++step_index_;
    swing_left_ground_ = false;
    samples_ = 0;
    return true;
  }
  int stance() const { return stance_; }
  std::uint32_t step_index() const { return step_index_; }

 private:
  double touchdown_force_;
  unsigned min_stance_;
  unsigned samples_ = 0;
  int stance_ = 0;
  std::uint32_t step_index_ = 0;
  bool swing_left_ground_ = false;
};

}  // namespace pivot::mujoco
