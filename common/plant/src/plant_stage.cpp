#include "pivot/plant/plant_stage.hpp"

#include "pivot/config/yaml_reader.hpp"
#include "pivot/log.hpp"
#include "pivot/model/joint_map.hpp"

namespace pivot {

PlantStage::PlantStage(const PlantServiceConfig& config, const BipedModel& model, InitialStates states, ErrorSink error)
    : config_(config),
      plant_(make_plant(config.engine, model, config.physics)),
      arbiter_(config.arbiter),
      control_(*plant_, std::move(states), config.control),
      error_(std::move(error)),
      lockstep_(config.lockstep) {
  const SimControlResult r = control_.reset(config.initial_state);
  if (r.rejected) throw ConfigError("initial_state '" + config.initial_state + "' of " + config.initial_states + ": " + r.message);
  log::info(r.message);
}

JointVector PlantStage::joint_velocity() const { return joint_readings(plant_->bodies()).velocity; }

void PlantStage::report(const std::string& kind, const std::string& what, double now) {
  if (error_) error_(what);
  if (const auto suppressed = throttle_.admit(kind, now))
    log::warn(what, *suppressed ? log::cat(" (+", *suppressed, " similar since the last report)") : std::string(), " [",
              counters().rejected, " rejected, ", plant_->clamped_count(), " clamped in total]");
}

void PlantStage::note(const CommandVerdict& v, const JointCommandSample& c, double now) {
  if (v.standby) return;  // a hot standby's samples: counted by the arbiter
  if (!v.accepted) report(refusal_name(v.refusal), "rejected JointCommand from '" + c.sender + "': " + v.reason, now);
}

void PlantStage::note_switch(const TickDecision& d) {
  if (!d.source_switch) return;
  const std::string what =
      "command source switched from '" + d.previous_sender + "' (" + lost_role_name(d.switch_cause) + ") to '" + d.sender + "' " +
      log::cat(d.switch_gap_s * 1e3) + " ms after the last good command of '" + d.previous_sender + "' (" +
      std::to_string(d.switch_gap_samples) + " samples; '" + d.sender + "' proven for " + std::to_string(d.switch_proven_answers) +
      " answers" +
      (d.switch_standbys_as_late
           ? "; every proven standby as far behind for " + std::to_string(d.switch_standbys_as_late) + " of those samples"
           : std::string()) +
      "), " + (d.switch_jump >= 0 ? "torque jump " + log::cat(d.switch_jump) + " N m" : std::string("at an impact")) +
      (d.switch_divergence >= 0 ? ", the lanes " + log::cat(d.switch_divergence) + " N m apart at the last sample both answered"
                                : std::string(", no sample both answered"));
  log::warn(what);
  if (error_) error_(what);
}

void PlantStage::receipt(const JointCommandSample& c) {
  if (!c.received_ns || (any_receipt_ && c.sensor_seq <= last_receipt_seq_)) return;  // unstamped, or not the first answer
  any_receipt_ = true;
  last_receipt_seq_ = c.sensor_seq;
  if (receipts_.size() < GroundTruthSample::kMaxCommandReceipts)
    receipts_.push_back({c.sensor_seq, c.received_ns});
  else
    ++receipts_dropped_;
}

void PlantStage::offer(const JointCommandSample& c, double now, Intake via) {
  if (!duplicates_.pass(c.writer, c.seq, via)) return;  // the other intake brought it first
  const CommandVerdict v = arbiter_.offer(c, seq_, now);
  if (v.accepted && !v.standby) receipt(c);
  note(v, c, now);
}

void PlantStage::tick(double now) {
  const TickDecision d = arbiter_.tick(seq_, stance_first_seq_, now, joint_velocity());
  if (!d.sender.empty() && first_owner_.empty())
    log::info("command source: '", first_owner_ = d.sender, "' drives the joints (the first good answer)");
  note_switch(d);
  if (!d.damping_transits_s.empty()) {  // before a new damping's entry: it reports the one before
    std::string held;                   // per sender: how long its answers had been in transit
    for (const auto& [sender, s] : d.damping_transits_s)
      held += (held.empty() ? "" : ", ") + ("'" + sender + "' ") + std::to_string(s * 1e3) + " ms";
    log::info("the last damping: the answers that arrived during it and the ", kTransitReportTicks,
              " ticks after it had been in transit (their sender's stamp to the plant) up to: ", held);
  }
  if (d.entered_fallback && d.source == TickSource::Watchdog)
    log::warn("commands stale for more than ", config_.arbiter.command_timeout_s, " s: damping at sample ", seq_, " (owner ",
              arbiter_.owner_report(seq_), "; ", arbiter_.standby_report(seq_, stance_first_seq_), ")");
  if (d.entered_fallback && d.source == TickSource::StanceSwitch)
    log::warn("the newest command is for the previous stance: damping until one for the new stance arrives (stance since sample ",
              stance_first_seq_, ", owner ", arbiter_.owner_report(seq_), "; ", arbiter_.standby_report(seq_, stance_first_seq_), ")");
  if (d.left_fallback) log::info("fresh commands again: torque control");
  if (d.entered_anticipation)
    log::info("impact: no answer for the new stance yet: the impact answer '", d.anticipation_sender,
              "' anticipated with its answer to sample ", d.anticipation_seq, " (", stance_first_seq_ - d.anticipation_seq,
              " before the impact) drives the joints until it comes");
  if (d.anticipation_error >= 0)
    log::info("the answer for the new stance came: it differs from the anticipated one by ", d.anticipation_error, " N m");
  if (d.entered_bridge)
    log::warn("impact: the owner '", d.sender, "' has not answered the new stance yet: the answer of '", d.bridge_sender,
              "' (proven, its agreement not yet) drives the joints until it does, instead of damping");
  if (d.redundancy_lost) {
    unprotected_since_ = now;
    const std::string what = "no standby ready to take over from '" + d.sender + "': a fault of it now would damp (" +
                             arbiter_.standby_report(seq_, stance_first_seq_) + ")";
    log::warn(what);
    if (error_) error_(what.substr(0, 200));  // ServiceStatus.last_error: the operator sees the redundancy is gone
  }
  if (d.redundancy_restored) {
    const std::string what = "redundancy restored: " + std::to_string(d.ready_standbys) + " standby ready to take over from '" + d.sender +
                             "' after " + log::cat(now - unprotected_since_) + " s without one";
    log::info(what);
    if (error_) error_(what);
  }
  if (estop_.engaged()) {  // latched: damping whatever the commands say
    ++estop_ticks_;
    step(arbiter_.damping(joint_velocity()), now);
    return;
  }
  if (d.source == TickSource::Hold) {  // hold the initial state until the controller is up
    ++seq_;
    return;
  }
  // seq_ is the newest sample published, one tick ago: its answer is due by now (a fallback
  // tick without it counts too: the command was not there).
  if (d.sensor_seq < seq_) ++late_ticks_;
  step(d.torque, now);
}

bool PlantStage::answer(const JointCommandSample& c, double now, Intake via) {
  if (!duplicates_.pass(c.writer, c.seq, via)) return false;  // the other intake brought it first
  CommandVerdict v;
  const auto p = arbiter_.pair(c, seq_, now, &v);
  // An answer to an older, re-published sample, or a standby writer's: skipped.
  if (p == CommandArbiter::Pairing::Old || p == CommandArbiter::Pairing::Standby) return false;
  note(v, c, now);
  if (p == CommandArbiter::Pairing::Future || p == CommandArbiter::Pairing::Refused) return false;
  if (p == CommandArbiter::Pairing::Answer) receipt(c);
  if (estop_.engaged()) {  // latched: the answer is not applied
    ++estop_ticks_;
    step(arbiter_.damping(joint_velocity()), now);
    return true;
  }
  // An invalid answer for this sample: safe torque, keep going.
  step(p == CommandArbiter::Pairing::Answer ? arbiter_.torque_of(c, joint_velocity()) : arbiter_.damping(joint_velocity()), now);
  return true;
}

bool PlantStage::unanswered(double now) {
  TickDecision d;
  if (const auto c = arbiter_.lockstep_takeover(seq_, stance_first_seq_, now, &d)) {
    note_switch(d);
    receipt(*c);
    step(arbiter_.torque_of(*c, joint_velocity()), now);
    return true;
  }
  note_switch(d);
  if (++unanswered_ % 20 == 1) log::warn("lockstep: no command for sensor sample ", seq_, " yet; waiting");
  return false;
}

bool PlantStage::control(const SimControlSample& s, double now) {
  if (controls_this_cycle_++ >= config_.control.max_per_tick) {
    ++flooded_;
    report("flood", "rejected SimControl: more than " + std::to_string(config_.control.max_per_tick) + " in one tick (a flood?)", now);
    return false;
  }
  const SimControlResult r = control_.apply(s);
  if (r.rejected)
    report("simcontrol", r.message, now);
  else if (!r.message.empty())
    log::info(r.message);
  if (r.lockstep) lockstep_ = *r.lockstep;
  if (!r.reset) return false;
  // Commands computed before the reset are for another state: the arbiter forgets them, and
  // the state after the reset is published as a new sample that starts a stance.
  arbiter_.reset();
  fall_reported_ = false;
  stance_first_seq_ = ++seq_;
  return true;
}

void PlantStage::estop(const EStopSample& s, double now) {
  const EStopLatch::Result r = estop_.apply(s, now);
  if (!r.changed) {
    log::info(r.message);
    return;
  }
  log::warn(r.message);
  if (error_) error_(r.message);
}

void PlantStage::step(const JointVector& torque, double now) {
  const StepEvents ev = plant_->step(torque);
  ++steps_;
  if (ev.clamped) report("clamp", "commanded torque beyond the limit: clamped", now);
  if (const std::uint64_t unresolved = plant_->coulomb_counts().unresolved; unresolved > coulomb_unresolved_seen_) {
    coulomb_unresolved_seen_ = unresolved;
    report("coulomb", log::cat("a step's foot forces were still off the friction cone after the re-solves (", unresolved, " such steps)"),
           now);
  }
  if (ev.impact) {
    stance_first_seq_ = seq_ + 1;  // the sample published next is the new stance's first
    log::info("impact: step ", plant_->step_index(), " at t = ", plant_->time(), " s, stance ", leg_name(plant_->frame().stance));
  }
  if (ev.fell && !fall_reported_) {
    fall_reported_ = true;
    const std::string what = "fallen: " + plant_->fall_reason();
    if (error_) error_(what);
    log::warn("robot fell at t = ", plant_->time(), " s: ", plant_->fall_reason(), " (stopped until SimControl reset)");
  }
  ++seq_;
}

PlantSample PlantStage::sample() {
  PlantSample s;
  s.truth = ground_truth(*plant_, seq_, arbiter_.counters().refused);
  s.sensors = plant_->sensors();
  s.truth.command_receipts.swap(receipts_);
  receipts_.clear();
  s.truth.command_receipts_dropped = receipts_dropped_;
  s.truth.late_command_ticks = late_ticks_;
  const ArbiterCounters& a = arbiter_.counters();
  s.truth.command_source = arbiter_.owner_name().value_or("");
  s.truth.source_switches = a.source_switches;
  s.truth.max_switch_jump = a.max_switch_jump;
  s.truth.max_lane_divergence = a.max_divergence;
  s.truth.damping_ticks = a.watchdog_ticks + a.stance_ticks + a.command_damping_ticks;
  s.truth.estopped = estop_.engaged();
  return s;
}

PlantStageCounters PlantStage::counters() const {
  const ArbiterCounters& a = arbiter_.counters();
  PlantStageCounters c;
  c.steps = steps_;
  c.rejected = a.refused + control_.rejected() + flooded_;
  c.fallbacks = a.watchdog_ticks + a.stance_ticks;
  c.source_switches = a.source_switches;
  c.flooded = flooded_;
  c.unanswered = unanswered_;
  c.late_commands = late_ticks_;
  c.estop_ticks = estop_ticks_;
  c.redundancy_losses = a.redundancy_losses;
  c.unprotected_ticks = a.unprotected_ticks;
  c.stance_bridge_ticks = a.stance_bridge_ticks;
  c.anticipated_ticks = a.anticipated_ticks;
  c.anticipated_impacts = a.anticipated_impacts;
  c.max_anticipation_error = a.max_anticipation_error;
  return c;
}

}  // namespace pivot
