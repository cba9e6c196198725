// The plant as a DDS service: subscribes JointCommand and SimControl, publishes SensorState,
// GroundTruth and ServiceStatus (docs/architecture.md, docs/messages.md). Wiring only: what
// it does with a command is pivot::CommandArbiter, with a SimControl pivot::SimControlHandler.
#include <chrono>
#include <thread>

#include "JointCommand.h"
#include "SimControl.h"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/ownership.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/log.hpp"
#include "pivot/log_throttle.hpp"
#include "pivot/config/plant_service_config.hpp"

namespace {

using namespace pivot;
using Clock = std::chrono::steady_clock;

class PlantService {
 public:
  PlantService(const PlantServiceConfig& cfg, const BipedModel& model, InitialStates states)
      : cfg_(cfg), plant_owner_(make_plant(cfg.engine, model, cfg.physics)), plant_(*plant_owner_),
        arbiter_(cfg.arbiter), control_(plant_, std::move(states), cfg.control), participant_(cfg.domain),
        t_sensor_(participant_, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream()),
        t_truth_(participant_, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream()),
        t_command_(participant_, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream()),
        t_control_(participant_, &pivot_msg_SimControl_desc, "SimControl", dds::qos::command()),
        w_sensor_(participant_, t_sensor_, dds::qos::stream()), w_truth_(participant_, t_truth_, dds::qos::stream()),
        r_command_(participant_, t_command_, dds::qos::command_stream_reader()),
        r_control_(participant_, t_control_, dds::qos::command_reader()), status_(participant_, cfg.name, cfg.status_period_s) {
    log::info(control_.reset(cfg.initial_state).message);  // the name was checked when the config was loaded
  }

  int run(double max_seconds) {
    log::info("running: ", plant_.engine(), " plant, ", cfg_.lockstep ? "lockstep" : "realtime", " clock, ",
              cfg_.physics.physics_rate_hz, " Hz, domain ", cfg_.domain, ", initial state '", control_.current_state(), "'");
    const auto start = Clock::now();
    const auto dt = std::chrono::nanoseconds(static_cast<long long>(1e9 / cfg_.physics.physics_rate_hz));
    auto next = Clock::now();
    publish_sample();
    while (!dds::stop_requested() && !(max_seconds > 0 && Clock::now() - start > std::chrono::duration<double>(max_seconds))) {
      handle_sim_control();
      heartbeat();
      if (control_.paused()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        next = Clock::now();
        continue;
      }
      JointVector torque;
      if (cfg_.lockstep) {
        if (!wait_lockstep_command(torque)) continue;
      } else {
        next += dt;
        if (Clock::now() > next + dt) {  // woke more than one tick late
          ++counters_.deadline_misses;
          next = Clock::now();
        }
        std::this_thread::sleep_until(next);
        take_commands();
        const TickDecision d = arbiter_.tick(stance_first_seq_, dds::steady_seconds(), joint_velocity());
        if (d.entered_fallback && d.source == TickSource::Watchdog)
          log::warn("commands stale for more than ", cfg_.arbiter.command_timeout_s, " s: damping");
        if (d.entered_fallback && d.source == TickSource::StanceSwitch)
          log::warn("the newest command is for the previous stance: damping until one for the new stance arrives");
        if (d.left_fallback) log::info("fresh commands again: torque control");
        if (d.source == TickSource::Hold) {  // hold the initial state until the controller is up
          ++seq_;
          publish_sample();
          continue;
        }
        torque = d.torque;
      }
      step(torque);
    }
    status_.tick(pivot_msg_STATE_STOPPING, counters(), true);
    log::info("stopped after ", counters_.loops, " steps (", plant_.time(), " s simulated)");
    return 0;
  }

 private:
  void step(const JointVector& torque) {
    const StepEvents ev = plant_.step(torque);
    ++counters_.loops;
    if (ev.clamped) report("clamp", "commanded torque beyond the limit: clamped");
    if (ev.impact) {
      stance_first_seq_ = seq_ + 1;  // the sample published next is the new stance's first
      log::info("impact: step ", plant_.step_index(), " at t = ", plant_.time(), " s, stance ", leg_name(plant_.frame().stance));
    }
    if (ev.fell && !fall_reported_) {
      fall_reported_ = true;
      status_.set_error("fallen: " + plant_.fall_reason());
      log::warn("robot fell at t = ", plant_.time(), " s: ", plant_.fall_reason(), " (stopped until SimControl reset)");
    }
    ++seq_;
    publish_sample();
  }

  JointVector joint_velocity() const { return joint_readings(plant_.bodies()).velocity; }

  // Every refusal is counted (arbiter counters -> ServiceStatus) and logged once per cause per second.
  void report(const std::string& kind, const std::string& what) {
    status_.set_error(what);
    if (const auto suppressed = throttle_.admit(kind, dds::steady_seconds()))
      log::warn(what, *suppressed ? log::cat(" (+", *suppressed, " similar since the last report)") : std::string(), " [",
                counters().rejected, " rejected, ", plant_.clamped_count(), " clamped in total]");
  }

  void note(const CommandVerdict& v, const JointCommandSample& c) {
    if (!v.accepted) report(refusal_name(v.refusal), "rejected JointCommand from '" + c.sender + "': " + v.reason);
    if (v.source_switch) {
      const std::string what = "command source switched from '" + v.previous_sender + "' to '" + c.sender + "' " +
                               std::to_string(v.switch_gap_s * 1e3) + " ms after the last command of '" + v.previous_sender + "'";
      log::warn(what);
      status_.set_error(what);
    }
  }
  void note(const SimControlResult& r) {
    if (r.rejected) report("simcontrol", r.message);
    else if (!r.message.empty()) log::info(r.message);
    if (r.reset) {
      fall_reported_ = false;
      publish_sample();
    }
    if (r.lockstep) cfg_.lockstep = *r.lockstep;
  }

  void take_commands() {
    while (auto m = r_command_.take()) {
      ++counters_.messages_in;
      const JointCommandSample c = dds::from_msg(*m);
      note(arbiter_.offer(c, seq_, dds::steady_seconds()), c);
    }
  }

  // Lockstep: waits for the command answering seq_; re-publishes the sample if unanswered.
  bool wait_lockstep_command(JointVector& out) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(cfg_.lockstep_resend_s);
    while (!dds::stop_requested()) {
      while (auto m = r_command_.take()) {
        ++counters_.messages_in;
        const JointCommandSample c = dds::from_msg(*m);
        CommandVerdict v;
        const auto p = arbiter_.pair(c, seq_, dds::steady_seconds(), &v);
        if (p == CommandArbiter::Pairing::Old) continue;  // an answer to an older sample
        note(v, c);
        if (p == CommandArbiter::Pairing::Future) continue;
        // An invalid answer for this sample: safe torque, keep going.
        out = p == CommandArbiter::Pairing::Answer ? arbiter_.torque_of(c, joint_velocity()) : arbiter_.damping(joint_velocity());
        return true;
      }
      if (Clock::now() >= deadline) {
        if (++unanswered_ % 20 == 1) log::warn("lockstep: no command for sensor sample ", seq_, " yet; waiting");
        publish_sample();
        heartbeat();
        handle_sim_control();
        return false;
      }
      r_command_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()));
    }
    return false;
  }

  // At most max_per_tick SimControl samples per tick are carried out; the rest of what is
  // queued is taken and refused as a flood (counted): the queue (resource limits) never stays
  // full, so neither the physics loop nor Cyclone's receive thread is held up by a flood.
  void handle_sim_control() {
    int n = 0;
    while (auto m = r_control_.take()) {
      ++counters_.messages_in;
      if (n++ < cfg_.control.max_per_tick) {
        note(control_.apply(dds::from_msg(*m)));
      } else {
        ++flooded_;
        report("flood", "rejected SimControl: more than " + std::to_string(cfg_.control.max_per_tick) + " in one tick (a flood?)");
      }
    }
  }

  dds::ServiceCounters counters() {
    dds::ServiceCounters c = counters_;
    const ArbiterCounters& a = arbiter_.counters();
    c.rejected = a.refused + control_.rejected() + flooded_ + dds::rejected_samples(r_control_.get()) + dds::rejected_samples(r_command_.get());
    c.fallbacks = a.watchdog_ticks + a.stance_ticks;
    c.source_switches = a.source_switches;
    return c;
  }

  void heartbeat() {
    const auto change = writers_.check(r_command_.get());  // a second writer of equal strength: reported
    counters_.input_writers = writers_.writers();
    if (change == dds::WriterConflictWatch::Change::Began)
      report("writers", std::to_string(writers_.writers()) + " JointCommand writers, two of them with the same ownership strength: "
                        "the owner is arbitrary (a second controller on the command topic?)");
    if (change == dds::WriterConflictWatch::Change::Ended) log::info("JointCommand writer conflict resolved: ", writers_.writers(), " writer(s)");
    const bool degraded = plant_.fallen() || arbiter_.in_fallback() || writers_.conflict();
    status_.tick(degraded ? pivot_msg_STATE_DEGRADED : pivot_msg_STATE_RUNNING, counters());
  }

  void publish_sample() {
    const GroundTruthSample g = ground_truth(plant_, seq_, arbiter_.counters().refused);
    w_sensor_.write(dds::to_msg(plant_.sensors(), seq_, g.stamp_ns));
    w_truth_.write(dds::to_msg(g));
    counters_.messages_out += 2;
  }

  PlantServiceConfig cfg_;
  std::unique_ptr<Plant> plant_owner_;
  Plant& plant_;
  CommandArbiter arbiter_;
  SimControlHandler control_;
  dds::Participant participant_;
  dds::Topic t_sensor_, t_truth_, t_command_, t_control_;
  dds::Writer<pivot_msg_SensorState> w_sensor_;
  dds::Writer<pivot_msg_GroundTruth> w_truth_;
  dds::Reader<pivot_msg_JointCommand> r_command_;
  dds::Reader<pivot_msg_SimControl> r_control_;
  dds::StatusPublisher status_;
  dds::ServiceCounters counters_;
  log::Throttle throttle_;
  std::uint64_t seq_ = 0, stance_first_seq_ = 0, unanswered_ = 0, flooded_ = 0;
  dds::WriterConflictWatch writers_;
  bool fall_reported_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  const dds::ServiceSpec spec{"plant", "plant.yaml", "The simulated plant (ODE or the paper's hybrid model) at 1 kHz.",
                              {{"--clock", "realtime | lockstep"}, {"--initial", "initial state name"},
                               {"--engine", "ode | model"}, {"--noise-seed", "sensor noise seed"}}};
  return dds::service_main(argc, argv, spec, [](const dds::ServiceArgs& args) {
    PlantServiceConfig cfg = load_plant_service_config(args.config);
    apply_plant_service_options(cfg, args.option("--clock"), args.option("--initial"), args.option("--engine"),
                                args.option("--noise-seed"));
    cfg.domain = dds::domain_from_env(args.domain.value_or(cfg.domain));
    log::service_name() = cfg.name;
    const BipedModel model(load_robot_parameters(cfg.robot));
    InitialStates states = load_initial_states(cfg.initial_states, model);
    if (!states.count(cfg.initial_state)) throw ConfigError("initial_state '" + cfg.initial_state + "' is not defined in " + cfg.initial_states);
    log::info("DDS config ", dds::ensure_loopback_config());
    PlantService service(cfg, model, std::move(states));
    return service.run(args.max_seconds);
  });
}
