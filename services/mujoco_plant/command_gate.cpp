#include "command_gate.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pivot::mujoco {

const char* tick_source_name(TickSource s) {
  switch (s) {
    case TickSource::Command: return "command";
    case TickSource::ImpactAnswer: return "impact answer";
    case TickSource::Damping: return "damping";
    case TickSource::Zero: return "zero";
    case TickSource::EStop: return "e-stop";
  }
  return "?";
}

CommandGate::CommandGate(const GateConfig& config) : config_(config) {}

bool CommandGate::offer(const pivot_msg_JointCommand& c) {
  const auto reject = [&](const std::string& why) {
    ++counters_.rejected;
    last_error_ = "JointCommand for sample " + std::to_string(c.sensor_seq) + " rejected: " + why;
    return false;
  };
  if (c.mode != pivot_msg_MODE_TORQUE && c.mode != pivot_msg_MODE_DAMPING && c.mode != pivot_msg_MODE_ZERO)
    return reject("unknown mode " + std::to_string(static_cast<int>(c.mode)));
  if (!std::isfinite(c.damping_gain)) return reject("damping gain not finite");
  if (c.damping_gain > config_.max_damping_gain) return reject("damping gain " + std::to_string(c.damping_gain) + " above the maximum");
  const double garbage = config_.reject_factor * config_.torque_limit;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(c.torque[i])) return reject("torque " + std::to_string(i) + " not finite");
    if (std::abs(c.torque[i]) > garbage) return reject("torque " + std::to_string(i) + " = " + std::to_string(c.torque[i]) + " N m");
    if (c.has_impact_torque && (!std::isfinite(c.impact_torque[i]) || std::abs(c.impact_torque[i]) > garbage))
      return reject("impact torque " + std::to_string(i) + " not finite or beyond the limit");
  }
  if (newest_ && c.sensor_seq < newest_->sensor_seq) {
    ++counters_.superseded;
    return false;
  }
  ++counters_.accepted;
  if (c.mode == pivot_msg_MODE_TORQUE &&
      std::any_of(std::begin(c.torque), std::end(c.torque), [&](double u) { return std::abs(u) > config_.torque_limit; }))
    ++counters_.clamped;
  newest_ = c;
  return true;
}

void CommandGate::new_stance(std::uint64_t first_seq) { stance_first_seq_ = first_seq; }

bool CommandGate::answers_current_stance() const { return newest_ && newest_->sensor_seq >= stance_first_seq_; }

void CommandGate::clear() {
  newest_.reset();
  stance_first_seq_ = 0;
}

std::optional<std::uint64_t> CommandGate::newest_answered() const {
  if (!newest_) return std::nullopt;
  return newest_->sensor_seq;
}

std::string CommandGate::owner() const {
  if (!newest_) return "";
  return std::string(newest_->sender, strnlen(newest_->sender, sizeof newest_->sender));
}

Torques CommandGate::damping(const Torques& qd, double gain) const {
  Torques u{};
  for (int i = 0; i < 6; ++i) u[i] = std::clamp(-gain * qd[i], -config_.torque_limit, config_.torque_limit);
  return u;
}

TickTorques CommandGate::decide(std::uint64_t due_seq, const Torques& qd) {
  TickTorques t;
  if (estopped_) {
    ++counters_.estop_ticks;
    t.torque = damping(qd, config_.damping_gain);
    t.source = TickSource::EStop;
    return t;
  }
  const auto fallback = [&] {
    ++counters_.fallback_ticks;
    t.torque = damping(qd, config_.damping_gain);
    t.source = TickSource::Damping;
    t.fallback = true;
    return t;
  };
  if (!newest_) return fallback();
  const pivot_msg_JointCommand& c = *newest_;
  if (c.sensor_seq < stance_first_seq_) {
    // Computed before the impact: its torque drives the previous stance's legs. Its anticipated
    // answer to the post-impact state may drive the first ticks ([PA eq. 4], docs/hardware.md).
    const bool anticipated = c.has_impact_torque && c.mode == pivot_msg_MODE_TORQUE &&
                             c.sensor_seq + static_cast<std::uint64_t>(config_.anticipation_samples) >= stance_first_seq_ &&
                             due_seq < stance_first_seq_ + static_cast<std::uint64_t>(config_.anticipation_ticks);
    if (!anticipated) return fallback();
    ++counters_.impact_answer_ticks;
    for (int i = 0; i < 6; ++i) t.torque[i] = std::clamp(c.impact_torque[i], -config_.torque_limit, config_.torque_limit);
    t.source = TickSource::ImpactAnswer;
    return t;
  }
  if (due_seq > c.sensor_seq + static_cast<std::uint64_t>(config_.timeout_samples)) return fallback();
  switch (c.mode) {
    case pivot_msg_MODE_TORQUE:
      for (int i = 0; i < 6; ++i) t.torque[i] = std::clamp(c.torque[i], -config_.torque_limit, config_.torque_limit);
      t.source = TickSource::Command;
      return t;
    case pivot_msg_MODE_DAMPING:
      t.torque = damping(qd, c.damping_gain > 0 ? c.damping_gain : config_.damping_gain);
      t.source = TickSource::Damping;
      return t;
    default: t.source = TickSource::Zero; return t;
  }
}

}  // namespace pivot::mujoco
