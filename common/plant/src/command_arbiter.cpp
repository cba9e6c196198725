#include "pivot/plant/command_arbiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace pivot {

void ArbiterConfig::validate() const {
  if (!(torque_limit > 0)) throw std::invalid_argument("torque limit must be > 0");
  if (!(reject_factor >= 1)) throw std::invalid_argument("reject_factor must be >= 1");
  if (!(command_timeout_s > 0)) throw std::invalid_argument("command_timeout_s must be > 0");
  if (!(damping_gain >= 0)) throw std::invalid_argument("damping_gain must be >= 0");
  if (!(max_damping_gain >= damping_gain)) throw std::invalid_argument("max_damping_gain must be >= damping_gain");
  if (!(tick_s > 0)) throw std::invalid_argument("tick must be > 0");
  if (!(agree_nm >= 0)) throw std::invalid_argument("agree_nm must be >= 0");
  if (anticipation_samples < 0 || anticipation_ticks < 0)
    throw std::invalid_argument("anticipation_samples and anticipation_ticks must be >= 0");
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
    case Refusal::Unranked: return "unranked";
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
  if (c.impact_torque)  // the anticipated answer to an impact: held to the same bounds, never clamped silently
    for (int i = 0; i < c.impact_torque->size(); ++i) {
      if (!std::isfinite((*c.impact_torque)(i))) return refuse(Refusal::NonFinite, "non-finite impact_torque[" + std::to_string(i) + "]");
      if (std::abs((*c.impact_torque)(i)) > cfg.torque_limit)
        return refuse(Refusal::OutOfRange, "impact_torque[" + std::to_string(i) + "] = " + std::to_string((*c.impact_torque)(i)) +
                                               " N m is beyond the limit (an anticipated answer is sent within it)");
    }
  v.accepted = true;
  return v;
}

namespace {
// A writer silent for longer than the command timeout was absent: it proves itself again.
ArbitrationConfig with_absence(const ArbiterConfig& c) {
  ArbitrationConfig o = c.ownership;
  if (c.tick_s > 0 && c.command_timeout_s > 0)
    o.absent_samples = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(c.command_timeout_s / c.tick_s)));
  return o;
}
}  // namespace

CommandArbiter::CommandArbiter(const ArbiterConfig& config) : config_(config), sources_(with_absence(config)) { config_.validate(); }

bool CommandArbiter::has_command() const {
  const auto o = sources_.owner();
  return o && sources_.source(*o)->has_answer;
}

bool CommandArbiter::awaiting_stance_answer(std::uint64_t newest_seq, std::uint64_t stance_first_seq) const {
  if (!has_command() || newest_seq != stance_first_seq) return false;
  for (const auto& [id, s] : sources_.sources())
    if (s.has_answer && !s.degraded && !s.garbage && s.seq >= stance_first_seq) return false;
  return true;
}

std::string CommandArbiter::standby_report(std::uint64_t newest, std::uint64_t stance_first) const {
  std::string out;
  const auto o = sources_.owner();
  for (const auto& [id, s] : sources_.sources()) {
    if (o == id || !s.has_answer) continue;
    const LostRole h = sources_.health(id, newest, stance_first);
    out += (out.empty() ? "" : "; ") + std::string("'") + s.answer.command.sender + "' answered " + std::to_string(s.seq) + " (" +
           std::to_string(newest >= s.seq ? newest - s.seq : 0) + " behind, " + (h == LostRole::None ? "healthy" : lost_role_name(h)) +
           ", " + std::to_string(s.good_streak) + " good and " + std::to_string(s.agree_streak) + " agreeing in a row)";
  }
  return out.empty() ? "no standby" : out;
}

std::string CommandArbiter::owner_report(std::uint64_t newest) const {
  const auto o = sources_.owner();
  if (!o || !sources_.source(*o)->has_answer) return "no owner";
  const auto& s = *sources_.source(*o);
  return "'" + s.answer.command.sender + "' answered " + std::to_string(s.seq) + " (" +
         std::to_string(newest >= s.seq ? newest - s.seq : 0) + " behind)";
}

std::optional<std::string> CommandArbiter::owner_name() const {
  const auto o = sources_.owner();
  if (!o || !sources_.source(*o)->has_answer) return std::nullopt;
  return sources_.source(*o)->answer.command.sender;
}

CommandVerdict CommandArbiter::refuse(CommandVerdict v) {
  ++counters_.refused;
  if (v.refusal == Refusal::Old)
    ++counters_.refused_old;
  else if (v.refusal == Refusal::Future)
    ++counters_.refused_future;
  else if (v.refusal == Refusal::Unranked)
    ++counters_.refused_unranked;
  else
    ++counters_.refused_invalid;
  return v;
}

bool CommandArbiter::admit(const JointCommandSample& c, CommandVerdict& v) {
  const auto& o = config_.ownership;
  if (c.writer_rank >= o.min_rank && c.writer_rank <= o.max_rank) return true;
  v.refusal = Refusal::Unranked;
  v.reason = "the writer has rank " + std::to_string(c.writer_rank) + " (its partition is not one the plant obeys), outside " +
             std::to_string(o.min_rank) + ".." + std::to_string(o.max_rank);
  v = refuse(v);
  return false;
}

void CommandArbiter::keep(const JointCommandSample& c, double now, CommandVerdict& v) {
  const bool degraded = c.mode != CommandMode::Torque;
  const auto role = sources_.answer(c.writer, c.writer_rank, c.sensor_seq, Received{c, now}, degraded, now);
  // Warmth: a standby's and the owner's torques for the same sample.
  if (const auto o = sources_.owner(); o && !degraded) {
    const auto& owner = sources_.source(*o)->answer.command;
    std::vector<std::pair<std::uint64_t, bool>> agreement;
    for (const auto& [id, s] : sources_.sources()) {
      if (id == *o || !s.has_answer || s.degraded || (id != c.writer && *o != c.writer)) continue;
      if (s.answer.command.sensor_seq == owner.sensor_seq && owner.mode == CommandMode::Torque) {
        const double diff = (s.answer.command.torque - owner.torque).cwiseAbs().maxCoeff();
        counters_.max_divergence = std::max(counters_.max_divergence, diff);
        divergence_[id] = diff;
        agreement.emplace_back(id, diff <= config_.agree_nm);
      }
    }
    for (const auto& [id, agrees] : agreement) sources_.agree(id, agrees), sources_.agree(*o, agrees);
  }
  if (role == SourceArbitration<Received>::Role::Owner) {
    ++counters_.accepted;
    if (v.clamped) ++counters_.clamped;
  } else {
    v.standby = true;
    v.accepted = false;  // valid, kept, but not driving the joints
    v.reason = "standby writer '" + c.sender + "' (rank " + std::to_string(c.writer_rank) + ")";
    ++counters_.standby;
  }
}

CommandVerdict CommandArbiter::offer(const JointCommandSample& c, std::uint64_t newest_seq, double now) {
  CommandVerdict v;
  if (!admit(c, v)) return v;
  if (collecting_transits_ && c.stamp_ns > 0 && c.received_ns > 0) {
    const double transit = static_cast<double>(c.received_ns - c.stamp_ns) * 1e-9;
    auto it = std::find_if(transits_s_.begin(), transits_s_.end(), [&](const auto& t) { return t.first == c.sender; });
    if (it == transits_s_.end())
      transits_s_.emplace_back(c.sender, transit);
    else
      it->second = std::max(it->second, transit);
  }
  if (c.sensor_seq > newest_seq) {
    v.refusal = Refusal::Future;
    v.reason = "JointCommand answers sensor sample " + std::to_string(c.sensor_seq) + ", newer than the newest published (" +
               std::to_string(newest_seq) + ")";
    sources_.garbage(c.writer, c.writer_rank, now);
    return refuse(v);
  }
  // The watchdog judges a command by the age of the sample it answers, not by when it
  // arrived: a controller answering samples older than the timeout is as good as absent.
  const double age = static_cast<double>(newest_seq - c.sensor_seq) * config_.tick_s;
  if (age > config_.command_timeout_s) {
    v.refusal = Refusal::Old;
    v.reason = "JointCommand for sensor sample " + std::to_string(c.sensor_seq) + " is " + std::to_string(age * 1e3) + " ms old (limit " +
               std::to_string(config_.command_timeout_s * 1e3) + " ms)";
    sources_.garbage(c.writer, c.writer_rank, now);
    return refuse(v);
  }
  v = check_command(c, config_);
  if (!v.accepted) {
    sources_.garbage(c.writer, c.writer_rank, now);
    return refuse(v);
  }
  keep(c, now, v);
  return v;
}

JointVector CommandArbiter::torque_of(const JointCommandSample& c, const JointVector& joint_velocity) const {
  switch (c.mode) {
    case CommandMode::Torque: return c.torque;
    case CommandMode::Damping: return -(c.damping_gain > 0 ? c.damping_gain : config_.damping_gain) * joint_velocity;
    default: return JointVector::Zero();
  }
}

void CommandArbiter::decide(std::uint64_t newest, std::uint64_t stance_first, double now, std::optional<std::uint64_t> late_samples,
                            TickDecision& d) {
  const auto dec = sources_.decide(newest, stance_first, now, late_samples);
  if (!dec.owner) return;
  d.sender = sources_.source(*dec.owner)->answer.command.sender;
  if (!dec.switched) return;
  ++counters_.source_switches;
  d.source_switch = true;
  d.switch_cause = dec.why;
  d.switch_gap_s = dec.since_previous_good_s;
  d.switch_gap_samples = dec.samples_since_previous_good;
  d.switch_standbys_as_late = dec.samples_standbys_as_late;
  d.previous_sender = sources_.source(*dec.previous)->answer.command.sender;
  const auto& owner = *sources_.source(*sources_.owner());
  const std::uint64_t streak = std::min(owner.good_streak, owner.agree_streak), rejoin = config_.ownership.rejoin_samples;
  d.switch_proven_answers = streak > rejoin ? streak - rejoin : 0;
  if (const auto it = divergence_.find(*dec.owner); it != divergence_.end()) {
    d.switch_divergence = it->second;
    counters_.max_switch_divergence = std::max(counters_.max_switch_divergence, it->second);
  }
  divergence_.erase(*dec.owner);  // the owner has no divergence from itself; the old owner gets its own as a standby
}

// The transit report of a damping (TickDecision::damping_transits_s): collected from its first
// tick until kTransitReportTicks ticks after its last, reported then (or when the next begins).
void CommandArbiter::report_transits(TickDecision& d) {
  const bool report =
      collecting_transits_ && (d.entered_fallback || (d.source == TickSource::Command && !d.left_fallback && --transit_ticks_left_ <= 0));
  if (report) {
    d.damping_transits_s = std::move(transits_s_);
    transits_s_.clear();
    collecting_transits_ = false;
  }
  if (d.entered_fallback) collecting_transits_ = true;
  if (d.left_fallback) transit_ticks_left_ = kTransitReportTicks;
}

TickDecision CommandArbiter::tick(std::uint64_t newest_seq, std::uint64_t stance_first_seq, double now, const JointVector& joint_velocity) {
  TickDecision d;
  decide(newest_seq, stance_first_seq, now, std::nullopt, d);
  if (!has_command()) return d;  // Hold
  const Received& r = sources_.source(*sources_.owner())->answer;
  const Received* used = &r;
  // Judged in samples, like offer(): a command answering one of the last timeout's samples is
  // fresh however long the plant itself was held up (a stalled plant core must not damp).
  const double age = static_cast<double>(newest_seq >= r.command.sensor_seq ? newest_seq - r.command.sensor_seq : 0) * config_.tick_s;
  if (age > config_.command_timeout_s) {
    d.source = TickSource::Watchdog;
    ++counters_.watchdog_ticks;
  } else if (r.command.sensor_seq < stance_first_seq) {
    // The bridge: a standby's good answer for the new stance rather than damping.
    const Received* bridge = nullptr;
    std::uint64_t freshest = 0;
    for (const auto& [id, s] : sources_.sources())
      if (id != *sources_.owner() && s.has_answer && !s.degraded && !s.garbage && s.seq >= stance_first_seq &&
          s.answer.command.mode == CommandMode::Torque && s.good_streak >= config_.ownership.rejoin_samples &&
          (!bridge || s.seq > freshest))
        bridge = &s.answer, freshest = s.seq;
    if (bridge) {
      used = bridge;
      d.source = TickSource::Command;
      d.stance_bridged = true;
      d.entered_bridge = !in_bridge_;
      d.bridge_sender = bridge->command.sender;
      ++counters_.stance_bridge_ticks;
    } else if (const Received* a = anticipation(newest_seq, stance_first_seq)) {
      used = a;
      d.source = TickSource::Command;
      d.impact_anticipated = true;
      d.entered_anticipation = !anticipated_;
      d.anticipation_sender = a->command.sender;
      d.anticipation_seq = a->command.sensor_seq;
      ++counters_.anticipated_ticks;
      if (d.entered_anticipation) ++counters_.anticipated_impacts;
    } else {
      d.source = TickSource::StanceSwitch;
      ++counters_.stance_ticks;
    }
  } else {
    d.source = TickSource::Command;
    if (r.command.mode != CommandMode::Torque) ++counters_.command_damping_ticks;  // the owner itself damps
  }
  in_bridge_ = d.stance_bridged;
  const bool fallback = d.source != TickSource::Command;
  d.sensor_seq = used->command.sensor_seq;
  d.torque = fallback               ? damping(joint_velocity)
             : d.impact_anticipated ? *used->command.impact_torque
                                    : torque_of(used->command, joint_velocity);
  if (anticipated_ && !fallback && !d.impact_anticipated) {  // the answer the anticipation stood in for
    d.anticipation_error = (d.torque - *anticipated_).cwiseAbs().maxCoeff();
    counters_.max_anticipation_error = std::max(counters_.max_anticipation_error, d.anticipation_error);
  }
  if (d.impact_anticipated)
    anticipated_ = d.torque;
  else
    anticipated_.reset();
  d.entered_fallback = fallback && !in_fallback_;
  d.left_fallback = !fallback && in_fallback_;
  report_transits(d);
  in_fallback_ = fallback;
  // The jump against the previous tick, within one stance: across an impact the joints swapped
  // roles and any controller's torque jumps, so such a switch is not measured (-1).
  if (d.source_switch && have_last_torque_) {
    d.switch_jump = last_torque_seq_ >= stance_first_seq && !fallback ? (d.torque - last_torque_).cwiseAbs().maxCoeff() : -1;
    counters_.max_switch_jump = std::max(counters_.max_switch_jump, d.switch_jump);
  }
  last_torque_ = d.torque;
  last_torque_seq_ = d.sensor_seq;
  have_last_torque_ = true;
  const auto within = static_cast<std::uint64_t>(std::llround(config_.command_timeout_s / config_.tick_s));
  d.ready_standbys = sources_.ready_standbys(newest_seq, within);
  const bool ready = d.ready_standbys > 0;
  if (ready && !protected_ && had_standby_) d.redundancy_restored = true;
  if (!ready && protected_) d.redundancy_lost = true, ++counters_.redundancy_losses;
  if (!ready && had_standby_) ++counters_.unprotected_ticks;
  had_standby_ = had_standby_ || ready;
  protected_ = ready;
  return d;
}

const CommandArbiter::Received* CommandArbiter::anticipation(std::uint64_t newest, std::uint64_t stance_first) const {
  if (config_.anticipation_samples <= 0 || newest + 1 > stance_first + static_cast<std::uint64_t>(config_.anticipation_ticks))
    return nullptr;
  // It stands in from the stance's first tick on, or not at all: one that comes later (a lane
  // far behind) answers a state the damped ticks since have left.
  if (newest != stance_first && !anticipated_) return nullptr;
  auto usable = [&](const Received& a) {
    return a.command.impact_torque && a.command.mode == CommandMode::Torque && a.command.sensor_seq < stance_first &&
           a.command.sensor_seq + static_cast<std::uint64_t>(config_.anticipation_samples) >= stance_first;
  };
  const auto owner = sources_.owner();
  if (owner && usable(sources_.source(*owner)->answer)) return &sources_.source(*owner)->answer;
  const Received* best = nullptr;
  for (const auto& [id, s] : sources_.sources())
    if (id != owner && s.has_answer && !s.degraded && !s.garbage && s.good_streak >= config_.ownership.rejoin_samples && usable(s.answer) &&
        (!best || s.answer.command.sensor_seq > best->command.sensor_seq))
      best = &s.answer;
  return best;
}

CommandArbiter::Pairing CommandArbiter::pair(const JointCommandSample& c, std::uint64_t current_seq, double now, CommandVerdict* out) {
  CommandVerdict v;
  Pairing p;
  const bool owner = !sources_.owner() || *sources_.owner() == c.writer;
  if (!admit(c, v)) {
    p = Pairing::Refused;
  } else if (c.sensor_seq < current_seq) {
    // Not a refusal: the answer to a sample re-published while its answer was on the way, or a
    // standby's answer to a sample the owner's answer already stepped. A standby's is kept (its
    // good answers in a row and its agreement count; it drives nothing).
    if (owner) {
      v.refusal = Refusal::Old;
      v.reason = "answer to sensor sample " + std::to_string(c.sensor_seq) + ", waiting for " + std::to_string(current_seq);
      ++counters_.lockstep_old;
      p = Pairing::Old;
    } else {
      v = check_command(c, config_);
      if (v.accepted) {
        keep(c, now, v);
      } else {
        sources_.garbage(c.writer, c.writer_rank, now);
        v = refuse(v);
      }
      v.standby = true;
      v.accepted = false;
      p = Pairing::Standby;
    }
  } else if (c.sensor_seq > current_seq) {
    v.refusal = Refusal::Future;
    v.reason = "JointCommand answers sensor sample " + std::to_string(c.sensor_seq) + ", newer than the newest published (" +
               std::to_string(current_seq) + ")";
    sources_.garbage(c.writer, c.writer_rank, now);
    v = refuse(v);
    p = Pairing::Future;
  } else {
    v = check_command(c, config_);
    if (!v.accepted) {
      sources_.garbage(c.writer, c.writer_rank, now);
      v = refuse(v);
      p = owner ? Pairing::Invalid : Pairing::Refused;
    } else {
      keep(c, now, v);
      p = v.standby ? Pairing::Standby : Pairing::Answer;
    }
  }
  if (out) *out = v;
  return p;
}

std::optional<JointCommandSample> CommandArbiter::lockstep_takeover(std::uint64_t current_seq, std::uint64_t stance_first_seq, double now,
                                                                    TickDecision* out) {
  TickDecision d;
  decide(current_seq, stance_first_seq, now, 0, d);  // lockstep: the owner has not answered the sample it waits for
  if (out) *out = d;
  if (!d.source_switch) return std::nullopt;
  ++counters_.lockstep_takeovers;
  const JointCommandSample& c = sources_.source(*sources_.owner())->answer.command;
  if (c.sensor_seq != current_seq) return std::nullopt;
  return c;
}

void CommandArbiter::reset() {
  sources_.forget_answers();
  in_fallback_ = false;
  transits_s_.clear();
  collecting_transits_ = false;
  have_last_torque_ = false;
  protected_ = false;
  in_bridge_ = false;
  anticipated_.reset();
  divergence_.clear();
}

}  // namespace pivot
