#pragma once
// Whether the MuJoCo plant takes a SimControl push (the limits of the simulated plant's
// sim_control section: force, duration, impulse |F| x duration). Empty: accepted.
#include <cmath>
#include <string>

#include "SimControl.h"

namespace pivot::mujoco {

struct PushLimits {
  double max_force_n = 5000, max_duration_s = 10, max_impulse_ns = 200;
};

inline std::string push_refusal(const pivot_msg_SimControl& c, const PushLimits& limits) {
  const double f = std::sqrt(c.push_force.x * c.push_force.x + c.push_force.y * c.push_force.y + c.push_force.z * c.push_force.z);
  if (!std::isfinite(f) || !std::isfinite(c.push_duration)) return "push not finite";
  if (c.push_body > pivot_msg_BODY_LEFT_TIBIA) return "push on an unknown body";
  if (c.push_duration <= 0 || c.push_duration > limits.max_duration_s)
    return "push duration out of (0, " + std::to_string(limits.max_duration_s) + "] s";
  if (f > limits.max_force_n) return "push force " + std::to_string(f) + " N above " + std::to_string(limits.max_force_n);
  if (f * c.push_duration > limits.max_impulse_ns)
    return "push impulse " + std::to_string(f * c.push_duration) + " N s above " + std::to_string(limits.max_impulse_ns);
  return "";
}

}  // namespace pivot::mujoco
