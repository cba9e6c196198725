#pragma once
// Validation of an incoming JointCommand before any of it reaches the motors.
#include <cmath>
#include <string>

#include "JointCommand.h"

namespace pivot::plant {

struct CommandVerdict {
  bool accepted = false;
  bool clamped = false;   // some torque beyond the limit (will be clamped)
  std::string reason;     // why it was rejected or clamped
};

// Rejected: unknown mode, non-finite torque or damping gain, |torque| > reject_factor * limit
// (garbage, not a control decision). Accepted but clamped: limit < |torque| <= reject limit.
inline CommandVerdict check_command(const pivot_msg_JointCommand& c, double limit, double reject_factor) {
  CommandVerdict v;
  if (c.mode != pivot_msg_MODE_TORQUE && c.mode != pivot_msg_MODE_DAMPING && c.mode != pivot_msg_MODE_ZERO) {
    v.reason = "unknown command mode " + std::to_string(static_cast<int>(c.mode));
    return v;
  }
  if (!std::isfinite(c.damping_gain)) {
    v.reason = "non-finite damping_gain";
    return v;
  }
  if (c.mode == pivot_msg_MODE_TORQUE) {
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite(c.torque[i])) {
        v.reason = "non-finite torque[" + std::to_string(i) + "]";
        return v;
      }
      if (std::abs(c.torque[i]) > reject_factor * limit) {
        v.reason = "torque[" + std::to_string(i) + "] = " + std::to_string(c.torque[i]) + " N m is out of range";
        return v;
      }
      if (std::abs(c.torque[i]) > limit) {
        v.clamped = true;
        v.reason = "torque[" + std::to_string(i) + "] = " + std::to_string(c.torque[i]) + " N m clamped to the limit";
      }
    }
  }
  v.accepted = true;
  return v;
}

}  // namespace pivot::plant
