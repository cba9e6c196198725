#include "pivot/plant/plant_tick_server.hpp"

#include <pthread.h>

#include <thread>

#include "pivot/log.hpp"
#include "pivot/realtime/cpu_placement.hpp"

namespace pivot {

namespace {
template <class D>
PlantTickServer::Clock::duration ticks_of(D d) {
  return std::chrono::duration_cast<PlantTickServer::Clock::duration>(d);
}
}  // namespace

PlantTickServer::PlantTickServer(const PlantServiceConfig& config, PlantStage& stage, PlantTransport& io, std::function<double()> seconds,
                                 bool listener)
    : cfg_(config),
      stage_(stage),
      io_(io),
      seconds_(std::move(seconds)),
      listener_(listener),
      schedule_(config.physics.physics_rate_hz,
                std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(config.backup_tick.grace_s))) {}

void PlantTickServer::run(double max_seconds, const std::function<bool()>& stopped) {
  log::info("running: ", stage_.plant().engine(), " plant, ", stage_.lockstep() ? "lockstep" : "realtime", " clock, ",
            cfg_.physics.physics_rate_hz, " Hz, domain ", cfg_.domain, ", initial state '", stage_.current_state(), "'");
  const auto end = Clock::now() + ticks_of(std::chrono::duration<double>(max_seconds));
  const auto running = [&] { return !stop_ && !stopped() && !(max_seconds > 0 && Clock::now() > end); };
  {
    const auto lock = io_.lock_inputs();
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
    auto lock = io_.lock_inputs();
    io_.take_controls();
    if (!stage_.lockstep()) {  // SimControl switched the clock to real time
      lock.unlock();           // the lock order is tick_mutex_, then the input lock
      const std::lock_guard tick(tick_mutex_);
      realtime_ = true;
      continue;
    }
    io_.heartbeat();
    if (stage_.paused()) {
      lock.unlock();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (listener_) {
      answer_commands();  // what arrived while paused
      if (Clock::now() - published_at_ > std::chrono::duration<double>(cfg_.lockstep_resend_s)) {
        stage_.unanswered(seconds_());  // a standby's answer may step it (a lockstep takeover)
        publish();
      }
      lock.unlock();
      io_.deliver_inputs(std::chrono::milliseconds(1));
      continue;
    }
    lock.unlock();
    if (wait_lockstep_answer(stopped)) {
      const auto again = io_.lock_inputs();
      publish();
    }
  }
  stop_ = true;
  if (backup.joinable()) backup.join();
}

// Real time: sleeps until the schedule's next tick is due for this server (the backup a grace
// later) and runs it unless the other server has. Sleeping first: after a tick's samples go
// out this thread does nothing that would delay the receive thread taking the answer.
template <class Running>
void PlantTickServer::serve_ticks(TickServer who, const Running& running) {
  std::unique_lock tick(tick_mutex_);
  while (realtime_ && running()) {
    const BackedUpTickSchedule::Wake w = schedule_.wake(who);
    tick.unlock();
    std::this_thread::sleep_until(w.at);
    tick.lock();
    if (realtime_ && schedule_.claim(w.tick, who)) serve_tick();
  }
}

// The claimed tick (under tick_mutex_): controls, the heartbeat, one physics step, its samples.
void PlantTickServer::serve_tick() {
  auto lock = io_.lock_inputs();
  io_.take_controls();
  if (stage_.lockstep()) {  // SimControl switched the clock to lockstep: the run loop takes over
    realtime_ = false;
    schedule_.restart(Clock::now());
    return;
  }
  io_.heartbeat();
  if (stage_.paused()) {
    schedule_.restart(Clock::now() + std::chrono::milliseconds(5));  // look again in 5 ms
    return;
  }
  if (!listener_) offer_commands();
  offer_second_intake();
  wait_for_stance_answer(lock);
  stage_.tick(seconds_());
  PlantSample s = next_sample();
  s.truth.backup_ticks = schedule_.ticks_by_backup();
  // Written without the input lock: the chain preempts this thread inside the write, and the
  // receive thread (above the chain) must be able to take the answer at once.
  lock.unlock();
  io_.write(s);
  schedule_.done(Clock::now());
}

// The first tick of a new stance waits up to stance_grace_s for the answer to the impact's
// sample (its plan starts there; without it the tick damps), the input lock released so the
// receive thread can hand it in. A hardware driver holds the previous torque as long.
void PlantTickServer::wait_for_stance_answer(std::unique_lock<std::mutex>& lock) {
  if (cfg_.stance_grace_s <= 0 || !listener_ || !stage_.awaiting_stance_answer()) return;
  const auto until = Clock::now() + ticks_of(std::chrono::duration<double>(cfg_.stance_grace_s));
  ++stance_waits_;
  while (Clock::now() < until && stage_.awaiting_stance_answer()) {
    lock.unlock();
    std::this_thread::sleep_for(std::chrono::microseconds(20));
    lock.lock();
    offer_second_intake();
  }
  if (stage_.awaiting_stance_answer()) ++stance_waits_expired_;
}

// The backup tick thread: on its own core at the plant's priority (what the system did not
// permit is logged and the thread serves anyway).
template <class Running>
void PlantTickServer::serve_backup(const Running& running) {
  pthread_setname_np(pthread_self(), "plant-backup");
  CpuPlacement place;
  place.cpus = {cfg_.backup_tick.cpu};
  place.fifo_priority = cfg_.placement.fifo_priority;
  const PlacementOutcome o = apply_cpu_placement(place);
  for (const std::string& a : o.applied) log::info("placement of the backup tick: ", a);
  for (const std::string& w : o.skipped) log::warn("placement of the backup tick: ", w);
  {
    const auto lock = io_.lock_inputs();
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

void PlantTickServer::on_commands() {
  if (stage_.lockstep())
    answer_commands();
  else
    offer_commands();
}

// Real time: every command to the arbiter; the tick uses the owner's newest.
void PlantTickServer::offer_commands() {
  while (auto c = io_.take_command()) stage_.offer(*c, seconds_());
}

void PlantTickServer::offer_second_intake() {
  while (auto c = io_.take_second_intake()) stage_.offer(*c, seconds_(), Intake::Second);
}

// Lockstep, listener delivery (under the input lock): a command answering the current sample
// steps the plant, and the next sample goes out at once.
void PlantTickServer::answer_commands() {
  if (stage_.paused()) return;  // taken when resumed
  while (auto c = io_.take_command())
    if (stage_.answer(*c, seconds_())) publish();
  // A plant switched to lockstep at run time keeps its relay: lane b's answers come through it
  // (polled, no listener: one step per look, the next answer is not in the ring yet anyway).
  while (auto c = io_.take_second_intake())
    if (stage_.answer(*c, seconds_(), Intake::Second)) {
      publish();
      break;
    }
}

// Lockstep, waitset delivery: waits for the command answering the current sample (true: the
// plant stepped); re-publishes the sample if it stays unanswered for lockstep_resend_s.
bool PlantTickServer::wait_lockstep_answer(const std::function<bool()>& stopped) {
  const auto deadline = Clock::now() + ticks_of(std::chrono::duration<double>(cfg_.lockstep_resend_s));
  while (!stopped()) {
    {
      const auto lock = io_.lock_inputs();
      while (auto c = io_.take_command())
        if (stage_.answer(*c, seconds_())) return true;
      if (Clock::now() >= deadline) {
        stage_.unanswered(seconds_());
        publish();
        return false;
      }
    }
    io_.wait_for_command(std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()));
  }
  return false;
}

PlantSample PlantTickServer::next_sample() {
  samples_out_ += 1;
  published_at_ = Clock::now();
  return stage_.sample();
}

void PlantTickServer::publish() { io_.write(next_sample()); }

std::string PlantTickServer::summary() const {
  const PlantStageCounters c = stage_.counters();
  std::string s =
      std::to_string(c.steps) + " steps (" + std::to_string(stage_.plant().time()) + " s simulated); " + std::to_string(c.late_commands) +
      " ticks stepped before their command arrived, " + std::to_string(deadline_misses()) + " deadline misses, " +
      std::to_string(c.fallbacks) + " damping ticks, " + std::to_string(c.source_switches) + " command source switches, " +
      std::to_string(stance_waits_) + " impacts waited for (" + std::to_string(stance_waits_expired_) + " in vain, grace " +
      std::to_string(cfg_.stance_grace_s * 1e3) + " ms), " + std::to_string(c.redundancy_losses) + " losses of redundancy (" +
      std::to_string(c.unprotected_ticks) + " ticks without a ready standby), " + std::to_string(c.stance_bridge_ticks) +
      " impact ticks bridged by a standby, " + std::to_string(c.anticipated_ticks) + " driven by an anticipated impact answer (" +
      std::to_string(c.anticipated_impacts) + " impacts, anticipation error max " + std::to_string(c.max_anticipation_error) + " N m)";
  if (!stage_.lockstep())
    s += "; ticks served by the backup: " + std::to_string(ticks_by_backup()) + " of " +
         std::to_string(ticks_by_primary() + ticks_by_backup());
  if (const IntakeDuplicates& d = stage_.intake_duplicates(); d.second_passed() + d.duplicates() > 0)
    s += "; second intake: " + std::to_string(d.second_passed()) + " commands it brought first, " + std::to_string(d.duplicates()) +
         " second copies dropped";
  return s;
}

}  // namespace pivot
