#pragma once
// A push on a walking robot at a point of its gait (pivot robustness, pivot sim --push): after
// a given number of impacts, a phase of the last step's period later, a horizontal force on one
// body for a while.
#include <string>

#include "pivot/plant/plant.hpp"

namespace pivot {

// A push on a body for `duration_s` during step `step` (counted from the start; even steps
// are right-stance steps from a right-stance start), `phase` of the previous step's period
// after that step's impact. The direction is horizontal, in the robot's heading frame: 0 is
// forward, pi/2 to the robot's left.
struct PushSpec {
  double impulse_ns = 0;  // |F| duration [N s]
  double direction_rad = 0;
  double phase = 0;  // [0, 1)
  double duration_s = 0.1;
  unsigned step = 2;
  int body = kPhysTorso;
};

// "STEP,PHASE,DIRECTION_DEG,IMPULSE_NS" (e.g. "20,0,135,12"); throws std::invalid_argument
// naming what is wrong.
PushSpec parse_push_spec(const std::string& text);

// Applies one PushSpec to a plant it is shown after every tick. Counts the impacts from the
// first poll (the start); on the tick that reaches `phase` of the last period after impact
// number `step`, pushes (the heading then sets the direction).
class ScheduledPush {
 public:
  ScheduledPush(const PushSpec& push, double dt) : push_(push), dt_(dt) {}
  // Once after the reset (impact = false) and after every tick. True on the poll that pushed.
  bool poll(Plant& plant, bool impact);
  bool pushed() const { return pushed_; }
  double push_time() const { return t_pushed_; }

 private:
  PushSpec push_;
  double dt_;
  unsigned impacts_ = 0;
  double last_impact_ = 0, period_ = 0, t_pushed_ = 0;
  bool started_ = false, pushed_ = false;
};

}  // namespace pivot
