#include "pivot/plant/sim_control.hpp"

#include <sstream>

namespace pivot {

SimControlHandler::SimControlHandler(Plant& plant, InitialStates states, const SimControlConfig& config)
    : plant_(plant), states_(std::move(states)), config_(config) {}

SimControlResult SimControlHandler::refuse(const std::string& why) {
  ++rejected_;
  SimControlResult r;
  r.rejected = true;
  r.message = "rejected SimControl: " + why;
  return r;
}

SimControlResult SimControlHandler::reset(const std::string& name) {
  const auto it = states_.find(name);
  if (it == states_.end()) return refuse("unknown initial state '" + name + "'; keeping the current state");
  StanceFrame f;
  f.stance = it->second.stance;
  plant_.reset(f, it->second.state.q, it->second.state.qd);
  current_ = name;
  SimControlResult r;
  r.reset = true;
  r.message = "reset to initial state '" + name + "' (stance " + leg_name(f.stance) + ")";
  return r;
}

SimControlResult SimControlHandler::apply(const SimControlSample& c) {
  SimControlResult r;
  switch (c.command) {
    case SimCommand::Reset: return reset(c.initial_state.empty() ? current_ : c.initial_state);
    case SimCommand::Pause:
      paused_ = true;
      r.message = "paused";
      return r;
    case SimCommand::Resume:
      paused_ = false;
      r.message = "resumed";
      return r;
    case SimCommand::Push: {
      if (!c.push_force.allFinite() || !std::isfinite(c.push_duration) || c.push_duration < 0 ||
          c.push_duration > config_.max_push_duration_s)
        return refuse("push with a non-finite force or a duration outside [0, " + std::to_string(config_.max_push_duration_s) + "] s");
      if (c.push_force.norm() > config_.max_push_force_n)
        return refuse("push of " + std::to_string(c.push_force.norm()) + " N is above the limit of " +
                      std::to_string(config_.max_push_force_n) + " N");
      if (const double impulse = c.push_force.norm() * c.push_duration; impulse > config_.max_push_impulse_ns)
        return refuse("push of " + std::to_string(impulse) + " N s (" + std::to_string(c.push_force.norm()) + " N for " +
                      std::to_string(c.push_duration) + " s) is above the impulse limit of " + std::to_string(config_.max_push_impulse_ns) +
                      " N s");
      if (c.push_body < 0 || c.push_body >= kNumLinks) return refuse("push on unknown body " + std::to_string(c.push_body));
      plant_.push(c.push_body, c.push_force, c.push_duration);
      std::ostringstream os;
      os << "push " << c.push_force.transpose() << " N on " << physical_link_name(c.push_body) << " for " << c.push_duration << " s";
      r.message = os.str();
      return r;
    }
    case SimCommand::SetClock:
      if (!c.lockstep) return refuse("unknown clock mode");
      r.lockstep = c.lockstep;
      r.message = std::string("clock mode: ") + (*c.lockstep ? "lockstep" : "realtime");
      return r;
    case SimCommand::Unknown: break;
  }
  return refuse("unknown command " + std::to_string(c.raw_command));
}

}  // namespace pivot
