// The plant as a DDS service: subscribes JointCommand and SimControl, publishes SensorState,
// GroundTruth and ServiceStatus (docs/architecture.md, docs/messages.md). Wiring only: what
// it does with a command or a SimControl is pivot::PlantStage, its schedule
// pivot::BackedUpTickSchedule (served by this thread and, on another core, a backup thread).
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "EStop.h"
#include "JointCommand.h"
#include "SimControl.h"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/input_pump.hpp"
#include "pivot/dds/authority.hpp"
#include "pivot/dds/writer_count.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/log.hpp"
#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/plant/plant_stage.hpp"
#include "pivot/plant/backed_up_tick_schedule.hpp"
#include "pivot/realtime/idle_poller.hpp"

namespace {

using namespace pivot;
using Clock = std::chrono::steady_clock;

class PlantService {
 public:
  PlantService(const PlantServiceConfig& cfg, const BipedModel& model, InitialStates states)
      : cfg_(cfg),
        participant_(cfg.domain),
        t_sensor_(participant_, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream()),
        t_truth_(participant_, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream()),
        t_command_(participant_, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream()),
        t_control_(participant_, &pivot_msg_SimControl_desc, "SimControl", dds::qos::command()),
        t_estop_(participant_, &pivot_msg_EStop_desc, "EStop", dds::qos::command()),
        w_sensor_(participant_, t_sensor_, dds::qos::stream()),
        w_truth_(participant_, t_truth_, dds::qos::stream()),
        r_command_(participant_, t_command_, dds::qos::command_stream_reader()),
        r_control_(participant_, t_control_, dds::qos::command_reader()),
        r_estop_(participant_, t_estop_, dds::qos::command_reader()),
        status_(participant_, cfg.name, cfg.status_period_s),
        stage_(cfg, model, std::move(states), [this](const std::string& e) { status_.set_error(e); }),
        schedule_(cfg.physics.physics_rate_hz,
                  std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(cfg.backup_tick.grace_s))),
        commands_(participant_, cfg.delivery, [this] { on_commands(); }) {}

  int run(double max_seconds) {
    log::info("running: ", stage_.plant().engine(), " plant, ", stage_.lockstep() ? "lockstep" : "realtime", " clock, ",
              cfg_.physics.physics_rate_hz, " Hz, domain ", cfg_.domain, ", initial state '", stage_.current_state(), "'");
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(max_seconds));
    const auto running = [&] { return !stop_ && !dds::stop_requested() && !(max_seconds > 0 && Clock::now() > end); };
    // Listener delivery: commands are taken in Cyclone's receive thread as they arrive, stamped
    // with their reception time (on_commands). In lockstep the answer steps the plant and
    // publishes the next sample there; this loop only handles SimControl, the heartbeat and the
    // re-publication of an unanswered sample. In real time the arbiter has them by the tick.
    const bool listen = cfg_.delivery == InputDelivery::Listener;
    if (listen) commands_.attach(r_command_);
    {
      const auto lock = commands_.lock();
      publish();
    }
    realtime_ = !stage_.lockstep();
    std::thread backup;
    if (cfg_.backup_tick.cpu >= 0) backup = std::thread([&] { serve_backup(running); });
    while (running()) {
      if (realtime_) {
        {
          const std::lock_guard tick(tick_mutex_);
          schedule_.restart(Clock::now() + schedule_.period());
        }
        serve_ticks(TickServer::Primary, running);  // until stopped or switched to lockstep
        continue;
      }
      auto lock = commands_.lock();
      take_sim_control();
      if (!stage_.lockstep()) {  // SimControl switched the clock to real time
        lock.unlock();           // the lock order is tick_mutex_, then the pump's
        const std::lock_guard tick(tick_mutex_);
        realtime_ = true;
        continue;
      }
      heartbeat();
      if (stage_.paused()) {
        lock.unlock();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (listen) {
        answer_commands();  // what arrived while paused
        if (Clock::now() - published_at_ > std::chrono::duration<double>(cfg_.lockstep_resend_s)) {
          stage_.unanswered(dds::steady_seconds());  // a standby's answer may step it (a lockstep takeover)
          publish();
        }
        lock.unlock();
        commands_.pump(std::chrono::milliseconds(1));
        continue;
      }
      if (wait_lockstep_answer()) publish();
    }
    stop_ = true;
    if (backup.joinable()) backup.join();
    const auto lock = commands_.lock();
    status_.tick(pivot_msg_STATE_STOPPING, counters(), true);
    const PlantStageCounters c = stage_.counters();
    log::info("stopped after ", c.steps, " steps (", stage_.plant().time(), " s simulated); ", c.late_commands,
              " ticks stepped before their command arrived, ", schedule_.misses(), " deadline misses, ", c.fallbacks, " damping ticks, ",
              c.source_switches, " command source switches, ", stance_waits_, " impacts waited for (", stance_waits_expired_,
              " in vain, grace ", cfg_.stance_grace_s * 1e3, " ms), ", c.redundancy_losses, " losses of redundancy (", c.unprotected_ticks,
              " ticks without a ready standby), ", c.stance_bridge_ticks, " impact ticks bridged by a standby, ", c.anticipated_ticks,
              " driven by an anticipated impact answer (", c.anticipated_impacts, " impacts, anticipation error max ",
              c.max_anticipation_error, " N m)",
              stage_.lockstep() ? ""
                                : "; ticks served by the backup: " + std::to_string(schedule_.ticks_by_backup()) + " of " +
                                      std::to_string(schedule_.ticks_by_primary() + schedule_.ticks_by_backup()));
    return 0;
  }

 private:
  // Real time: sleeps until the schedule's next tick is due for this server (the backup a grace
  // later) and runs it unless the other server has. Sleeping first: after a tick's samples go
  // out this thread does nothing that would delay the receive thread taking the answer.
  template <class Running>
  void serve_ticks(TickServer who, const Running& running) {
    std::unique_lock tick(tick_mutex_);
    while (realtime_ && running()) {
      const BackedUpTickSchedule::Wake w = schedule_.wake(who);
      tick.unlock();
      std::this_thread::sleep_until(w.at);
      tick.lock();
      if (realtime_ && schedule_.claim(w.tick, who)) serve_tick();
    }
  }

  // The claimed tick (under tick_mutex_): SimControl, the heartbeat, one physics step, and its
  // samples written.
  void serve_tick() {
    auto lock = commands_.lock();
    take_sim_control();
    if (stage_.lockstep()) {  // SimControl switched the clock to lockstep: the run loop takes over
      realtime_ = false;
      schedule_.restart(Clock::now());
      return;
    }
    heartbeat();
    if (stage_.paused()) {
      schedule_.restart(Clock::now() + std::chrono::milliseconds(5));  // look again in 5 ms
      return;
    }
    if (cfg_.delivery != InputDelivery::Listener) offer_commands();
    wait_for_stance_answer(lock);
    stage_.tick(dds::steady_seconds());
    PlantSample s = next_sample();
    s.truth.backup_ticks = schedule_.ticks_by_backup();
    // Written without the pump's lock: the chain preempts this thread inside the write, and the
    // receive thread (above the chain) must be able to take the answer at once.
    lock.unlock();
    write(s);
    schedule_.done(Clock::now());
  }

  // The first tick of a new stance waits up to stance_grace_s for the answer to the impact's
  // sample (its plan starts there; without it the tick damps): the pump's lock released so the
  // receive thread can hand it in. A hardware driver holds the previous torque as long.
  void wait_for_stance_answer(std::unique_lock<std::mutex>& lock) {
    if (cfg_.stance_grace_s <= 0 || cfg_.delivery != InputDelivery::Listener || !stage_.awaiting_stance_answer()) return;
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg_.stance_grace_s));
    ++stance_waits_;
    while (Clock::now() < until && stage_.awaiting_stance_answer()) {
      lock.unlock();
      std::this_thread::sleep_for(std::chrono::microseconds(20));
      lock.lock();
    }
    if (stage_.awaiting_stance_answer()) ++stance_waits_expired_;
  }

  // The backup tick thread: pinned to its own core at the plant's priority.
  template <class Running>
  void serve_backup(const Running& running) {
    pthread_setname_np(pthread_self(), "plant-backup");
    CpuPlacement p;
    p.cpus = {cfg_.backup_tick.cpu};
    p.fifo_priority = cfg_.placement.fifo_priority;
    dds::place_thread(p, "the backup tick");
    {
      const auto lock = commands_.lock();
      if (!stage_.prepare_thread()) {
        log::warn("backup tick: the ", stage_.plant().engine(), " engine refused a second thread: no backup");
        return;
      }
    }
    log::info("backup tick: serves a tick not started ", cfg_.backup_tick.grace_s * 1e6, " us after it was due, from core ",
              cfg_.backup_tick.cpu);
    while (running()) {
      if (realtime_)
        serve_ticks(TickServer::Backup, running);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(5));  // lockstep: the run loop serves
    }
  }

  // The next JointCommand with who wrote it (the stage arbitrates between writers) and, taken
  // by the listener, when it arrived (wall clock, as DDS source stamps).
  std::optional<JointCommandSample> take_command() {
    dds_sample_info_t info;
    const auto m = r_command_.take(info);
    if (!m) return std::nullopt;
    ++counters_.messages_in;
    JointCommandSample c = dds::from_msg(*m);
    if (cfg_.delivery == InputDelivery::Listener) c.received_ns = dds::wall_ns();
    c.writer = info.publication_handle;
    c.writer_rank = dds::command_rank(partitions_.of(r_command_.get(), info.publication_handle));
    return c;
  }

  // The pump's handler (under its lock).
  void on_commands() {
    if (stage_.lockstep())
      answer_commands();
    else
      offer_commands();
  }

  // Real time: every command to the arbiter; the tick uses the owner's newest.
  void offer_commands() {
    while (auto c = take_command()) stage_.offer(*c, dds::steady_seconds());
  }

  // Lockstep, listener delivery (under the pump's lock): a command answering the current
  // sample steps the plant, and the next sample goes out at once.
  void answer_commands() {
    if (stage_.paused()) return;  // taken when resumed
    while (auto c = take_command())
      if (stage_.answer(*c, dds::steady_seconds())) publish();
  }

  // Lockstep, waitset delivery: waits for the command answering the current sample (true: the plant stepped);
  // re-publishes the sample if it stays unanswered for lockstep_resend_s.
  bool wait_lockstep_answer() {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg_.lockstep_resend_s));
    while (!dds::stop_requested()) {
      while (auto c = take_command())
        if (stage_.answer(*c, dds::steady_seconds())) return true;
      if (Clock::now() >= deadline) {
        stage_.unanswered(dds::steady_seconds());
        publish();
        return false;
      }
      r_command_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()));
    }
    return false;
  }

  // Everything queued is taken each cycle; the stage carries out max_per_tick and refuses the
  // rest as a flood, so the queue (resource limits) never stays full.
  void take_sim_control() {
    while (auto m = r_estop_.take()) {  // the e-stop first: it governs this very tick
      ++counters_.messages_in;
      stage_.estop(dds::from_msg(*m), dds::steady_seconds());
    }
    stage_.begin_cycle();
    while (auto m = r_control_.take()) {
      ++counters_.messages_in;
      if (stage_.control(dds::from_msg(*m), dds::steady_seconds())) publish();
    }
  }

  dds::ServiceCounters counters() {
    const PlantStageCounters s = stage_.counters();
    dds::ServiceCounters c = counters_;
    c.loops = s.steps;
    c.deadline_misses = schedule_.misses();
    c.rejected = s.rejected + dds::rejected_samples(r_control_.get()) + dds::rejected_samples(r_command_.get());
    c.fallbacks = s.fallbacks;
    c.source_switches = s.source_switches;
    return c;
  }

  void heartbeat() {
    if (writers_.check(r_command_.get())) log::info(writers_.writers(), " JointCommand writer(s)");
    counters_.input_writers = writers_.writers();
    const bool degraded = stage_.degraded();
    status_.tick(degraded ? pivot_msg_STATE_DEGRADED : pivot_msg_STATE_RUNNING, counters());
  }

  // The sample to publish now (under the pump's lock).
  PlantSample next_sample() {
    counters_.messages_out += 2;
    published_at_ = Clock::now();
    return stage_.sample();
  }

  // Ground truth first: the sensor sample goes out last, as from hardware, and nothing of the
  // plant's own follows it on the chain's core. DDS writers are thread-safe: no lock needed.
  void write(const PlantSample& s) {
    w_truth_.write(dds::to_msg(s.truth));
    w_sensor_.write(dds::to_msg(s.sensors, s.truth.seq, s.truth.stamp_ns));
  }

  void publish() { write(next_sample()); }

  PlantServiceConfig cfg_;
  dds::Participant participant_;
  dds::Topic t_sensor_, t_truth_, t_command_, t_control_, t_estop_;
  dds::Writer<pivot_msg_SensorState> w_sensor_;
  dds::Writer<pivot_msg_GroundTruth> w_truth_;
  dds::Reader<pivot_msg_JointCommand> r_command_;
  dds::Reader<pivot_msg_SimControl> r_control_;
  dds::Reader<pivot_msg_EStop> r_estop_;
  dds::StatusPublisher status_;
  PlantStage stage_;
  BackedUpTickSchedule schedule_;
  std::mutex tick_mutex_;  // one tick at a time, whichever thread serves it
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{false};  // the clock: set under tick_mutex_
  dds::ServiceCounters counters_;
  dds::WriterCount writers_;
  dds::WriterPartitions partitions_;  // of each JointCommand writer: its rank
  Clock::time_point published_at_{};
  std::uint64_t stance_waits_ = 0, stance_waits_expired_ = 0;  // first ticks of a stance that waited for their answer; in vain
  dds::InputPump commands_;                                    // last: its listener goes first
};

}  // namespace

int main(int argc, char** argv) {
  const dds::ServiceSpec spec{"plant",
                              "plant.yaml",
                              "The simulated plant (ODE or the paper's hybrid model) at 1 kHz.",
                              {{"--clock", "realtime | lockstep"},
                               {"--initial", "initial state name"},
                               {"--engine", "ode | model"},
                               {"--noise-seed", "sensor noise seed"},
                               {"--robot", "the robot file the plant simulates (model error; the controller keeps its own)"},
                               {"--robot-scale", "factors on the plant's robot, e.g. torso_mass=1.1,femur_length=0.95"}}};
  return dds::service_main(argc, argv, spec, [](const dds::ServiceArgs& args) {
    PlantServiceConfig cfg = load_plant_service_config(args.config);
    apply_plant_service_options(cfg, args.option("--clock"), args.option("--initial"), args.option("--engine"),
                                args.option("--noise-seed"));
    apply_plant_robot_options(cfg, args.option("--robot"), args.option("--robot-scale"));
    cfg.domain = dds::domain_from_env(args.domain.value_or(cfg.domain));
    log::service_name() = cfg.name;
    const BipedModel model(plant_robot_parameters(cfg));
    if (!cfg.robot_scale.empty()) log::info("model error: the plant simulates ", cfg.robot, " scaled by ", to_string(cfg.robot_scale));
    InitialStates states = load_initial_states(cfg.initial_states, model);
    if (!states.count(cfg.initial_state))
      throw ConfigError("initial_state '" + cfg.initial_state + "' is not defined in " + cfg.initial_states);
    log::info("DDS config ", dds::ensure_loopback_config());
    if (cfg.lockstep && (!cfg.placement.cpus.empty() || cfg.placement.fifo_priority > 0 || cfg.placement.receive_fifo_priority > 0 ||
                         cfg.placement.lock_memory)) {
      // Lockstep runs flat out: at SCHED_FIFO it would starve every other process on its core.
      log::info("placement: skipped in lockstep (cores, SCHED_FIFO and mlockall are for real time)");
      cfg.placement.cpus.clear();
      cfg.placement.fifo_priority = 0;
      cfg.placement.receive_fifo_priority = 0;
      cfg.placement.lock_memory = false;
    }
    if (cfg.lockstep) cfg.backup_tick.cpu = -1;
    dds::place_service(cfg.placement);
    std::optional<IdlePoller> idle_poll;
    if (!cfg.placement.idle_poll_cpus.empty()) {
      idle_poll.emplace(cfg.placement.idle_poll_cpus);
      log::info("placement: ", idle_poll->spinners(), " core(s) kept out of their idle halt (idle_poll_cpus)");
      for (const std::string& pr : idle_poll->problems()) log::warn("placement: ", pr);
    }
    PlantService service(cfg, model, std::move(states));
    dds::place_receive_threads(cfg.placement);  // the participant's threads exist now
    return service.run(args.max_seconds);
  });
}
