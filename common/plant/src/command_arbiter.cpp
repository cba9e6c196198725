#include "pivot/plant/command_arbiter.hpp"

#include <cmath>
#include <stdexcept>

namespace pivot {

void ArbiterConfig::validate() const {
  if (!(torque_limit > 0)) throw std::invalid_argument("torque limit must be > 0");
  if (!(reject_factor >= 1)) throw std::invalid_argument("reject_factor must be >= 1");
  if (!(command_timeout_s > 0)) throw std::invalid_argument("command_timeout_s must be > 0");
  if (!(damping_gain >= 0)) throw std::invalid_argument("damping_gain must be >= 0");
  if (!(max_damping_gain >= damping_gain)) throw std::invalid_argument("max_damping_gain must be >= damping_gain");
  if (!(tick_s > 0)) throw std::invalid_argument("tick must be > 0");
  ownership.validate();
}

const char* refusal_name(Refusal r) {
  switch (r) {
    case Refusal::None: return "none";
    case Refusal::BadMode: return "mode";
    case Refusal::NonFinite: return "non-finite";
    case Refusal::OutOfRange: return "range";
    case Refusal::DampingGain: return "damping-gain";
    case Refusal::Future: return "future";
    case Refusal::Old: return "old";
    case Refusal::Strength: return "strength";
  }
  return "?";
}

const char* tick_source_name(TickSource s) {
  switch (s) {
    case TickSource::Hold: return "hold";
    case TickSource::Command: return "command";
    case TickSource::Watchdog: return "watchdog";
    case TickSource::StanceSwitch: return "stance-switch";
  }
  return "?";
}

CommandVerdict check_command(const JointCommandSample& c, const ArbiterConfig& cfg) {
  CommandVerdict v;
  auto refuse = [&](Refusal r, std::string why) {
    v.refusal = r;
    v.reason = std::move(why);
    return v;
  };
  if (c.mode == CommandMode::Unknown) return refuse(Refusal::BadMode, "unknown command mode " + std::to_string(c.raw_mode));
  if (!std::isfinite(c.damping_gain)) return refuse(Refusal::NonFinite, "non-finite damping_gain");
  if (c.mode == CommandMode::Damping && c.damping_gain > cfg.max_damping_gain)
    return refuse(Refusal::DampingGain, "damping_gain " + std::to_string(c.damping_gain) + " N m s/rad is above the plant's limit of " +
                                            std::to_string(cfg.max_damping_gain));
  if (c.mode == CommandMode::Torque) {
    for (int i = 0; i < c.torque.size(); ++i) {
      if (!std::isfinite(c.torque(i))) return refuse(Refusal::NonFinite, "non-finite torque[" + std::to_string(i) + "]");
      if (std::abs(c.torque(i)) > cfg.reject_factor * cfg.torque_limit)
        return refuse(Refusal::OutOfRange, "torque[" + std::to_string(i) + "] = " + std::to_string(c.torque(i)) + " N m is out of range");
      if (std::abs(c.torque(i)) > cfg.torque_limit) {
        v.clamped = true;
        v.reason = "torque[" + std::to_string(i) + "] = " + std::to_string(c.torque(i)) + " N m clamped to the limit";
      }
    }
  }
  v.accepted = true;
  return v;
}

CommandArbiter::CommandArbiter(const ArbiterConfig& config) : config_(config), ownership_(config.ownership) { config_.validate(); }

bool CommandArbiter::from_owner(const JointCommandSample& c, double now, CommandVerdict& v) {
  switch (ownership_.offer(c.writer, c.writer_strength, now)) {
    case WriterOwnership::Role::Owner: return true;
    case WriterOwnership::Role::Standby:
      v.standby = true;
      v.reason = "standby writer '" + c.sender + "' (strength " + std::to_string(c.writer_strength) + ")";
      ++counters_.standby;
      return false;
    case WriterOwnership::Role::OutOfRange:
      v.refusal = Refusal::Strength;
      v.reason = "the writer declares ownership strength " + std::to_string(c.writer_strength) + ", outside the allowed " +
                 std::to_string(config_.ownership.min_strength) + ".." + std::to_string(config_.ownership.max_strength);
      v = refuse(v);
      return false;
  }
  return false;
}

CommandVerdict CommandArbiter::refuse(CommandVerdict v) {
  ++counters_.refused;
  if (v.refusal == Refusal::Old) ++counters_.refused_old;
  else if (v.refusal == Refusal::Future) ++counters_.refused_future;
  else if (v.refusal == Refusal::Strength) ++counters_.refused_strength;
  else ++counters_.refused_invalid;
  return v;
}

void CommandArbiter::note_sender(const JointCommandSample& c, double now, CommandVerdict& v) {
  if (!last_sender_.empty() && c.sender != last_sender_) {
    ++counters_.source_switches;
    v.source_switch = true;
    v.switch_gap_s = now - last_sender_time_;
    v.previous_sender = last_sender_;
  }
  last_sender_ = c.sender;
  last_sender_time_ = now;
}

CommandVerdict CommandArbiter::offer(const JointCommandSample& c, std::uint64_t newest_seq, double now) {
  if (CommandVerdict w; !from_owner(c, now, w)) return w;
  if (c.sensor_seq > newest_seq) {
    CommandVerdict v;
    v.refusal = Refusal::Future;
    v.reason = "JointCommand answers sensor sample " + std::to_string(c.sensor_seq) + ", newer than the newest published (" +
               std::to_string(newest_seq) + ")";
    return refuse(v);
  }
  // The watchdog judges a command by the age of the sample it answers, not by when it
  // arrived: a controller answering samples older than the timeout is as good as absent.
  const double age = static_cast<double>(newest_seq - c.sensor_seq) * config_.tick_s;
  if (age > config_.command_timeout_s) {
    CommandVerdict v;
    v.refusal = Refusal::Old;
    v.reason = "JointCommand for sensor sample " + std::to_string(c.sensor_seq) + " is " + std::to_string(age * 1e3) +
               " ms old (limit " + std::to_string(config_.command_timeout_s * 1e3) + " ms)";
    return refuse(v);
  }
  CommandVerdict v = check_command(c, config_);
  if (!v.accepted) return refuse(v);
  ++counters_.accepted;
  if (v.clamped) ++counters_.clamped;
  note_sender(c, now, v);
  latest_ = c;
  have_command_ = true;
  last_command_time_ = now;
  return v;
}

JointVector CommandArbiter::torque_of(const JointCommandSample& c, const JointVector& joint_velocity) const {
  switch (c.mode) {
    case CommandMode::Torque: return c.torque;
    case CommandMode::Damping: return -(c.damping_gain > 0 ? c.damping_gain : config_.damping_gain) * joint_velocity;
    default: return JointVector::Zero();
  }
}

TickDecision CommandArbiter::tick(std::uint64_t stance_first_seq, double now, const JointVector& joint_velocity) {
  TickDecision d;
  if (!have_command_) return d;  // Hold
  if (now - last_command_time_ > config_.command_timeout_s) {
    d.source = TickSource::Watchdog;
    ++counters_.watchdog_ticks;
  } else if (latest_.sensor_seq < stance_first_seq) {
    d.source = TickSource::StanceSwitch;
    ++counters_.stance_ticks;
  } else {
    d.source = TickSource::Command;
  }
  const bool fallback = d.source != TickSource::Command;
  d.sensor_seq = latest_.sensor_seq;
  d.torque = fallback ? damping(joint_velocity) : torque_of(latest_, joint_velocity);
  d.entered_fallback = fallback && !in_fallback_;
  d.left_fallback = !fallback && in_fallback_;
  in_fallback_ = fallback;
  return d;
}

CommandArbiter::Pairing CommandArbiter::pair(const JointCommandSample& c, std::uint64_t current_seq, double now, CommandVerdict* out) {
  CommandVerdict v;
  Pairing p;
  if (!from_owner(c, now, v)) {
    p = v.standby ? Pairing::Standby : Pairing::Refused;
    if (out) *out = v;
    return p;
  }
  if (c.sensor_seq < current_seq) {
    // Not a refusal: the answer to a sample re-published while its answer was on the way.
    v.refusal = Refusal::Old;
    v.reason = "answer to sensor sample " + std::to_string(c.sensor_seq) + ", waiting for " + std::to_string(current_seq);
    ++counters_.lockstep_old;
    p = Pairing::Old;
  } else if (c.sensor_seq > current_seq) {
    v.refusal = Refusal::Future;
    v.reason = "JointCommand answers sensor sample " + std::to_string(c.sensor_seq) + ", newer than the newest published (" +
               std::to_string(current_seq) + ")";
    v = refuse(v);
    p = Pairing::Future;
  } else {
    v = check_command(c, config_);
    if (!v.accepted) {
      v = refuse(v);
      p = Pairing::Invalid;
    } else {
      ++counters_.accepted;
      if (v.clamped) ++counters_.clamped;
      note_sender(c, now, v);
      latest_ = c;
      have_command_ = true;
      last_command_time_ = now;
      p = Pairing::Answer;
    }
  }
  if (out) *out = v;
  return p;
}

void CommandArbiter::reset() {
  have_command_ = false;
  in_fallback_ = false;
}

}  // namespace pivot
