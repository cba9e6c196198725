#pragma once
// The plant's clock and its threads, without DDS: who serves each tick and when.
//   Real time: ticks at physics_rate_hz on a BackedUpTickSchedule, served by the thread that
//     calls run() and, with backup_tick.cpu >= 0, by a backup thread on that core a grace
//     later (whichever claims the tick first runs it). A tick: the controls (e-stop, then
//     SimControl), the heartbeat, the commands offered to the arbiter (own-loop delivery; a
//     receive thread offers them as they arrive), the first tick of a new stance waiting up to
//     stance_grace_s for its answer with the input lock released, one step, and its samples
//     written outside the input lock (the receive thread must take the next answer at once).
//     Each tick, and each look during that wait, also takes what the second intake brought
//     (a relay on another core): a tick served while the receive thread's core is stalled
//     still has the answers of the lane on the other core.
//   Lockstep: a sample goes out; the command answering it steps the plant and the next goes
//     out, in the receive thread (listener delivery) or in run()'s loop (waitset delivery); a
//     sample unanswered for lockstep_resend_s is offered to the stage as unanswered (a
//     standby's answer may step it) and written again.
//   A SimControl switches the clock either way; a pause holds both.
// Lock order: the tick mutex, then the transport's input lock.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "pivot/model/joint_command.hpp"
#include "pivot/plant/backed_up_tick_schedule.hpp"
#include "pivot/plant/plant_service_config.hpp"
#include "pivot/plant/plant_stage.hpp"

namespace pivot {

// What the tick server needs from its transport (the DDS plant service implements it).
class PlantTransport {
 public:
  virtual ~PlantTransport() = default;
  // The lock under which the transport's receive thread hands in commands.
  virtual std::unique_lock<std::mutex> lock_inputs() = 0;
  // Under the input lock: e-stops then SimControl to the stage (PlantTickServer::publish when
  // one asks for a sample), the heartbeat, and the next received command.
  virtual void take_controls() = 0;
  virtual void heartbeat() = 0;
  virtual std::optional<JointCommandSample> take_command() = 0;
  // Under the input lock, real time: the next command of the second intake (a relay's receive
  // threads on another core, pivot/plant/command_ring.hpp); none without one.
  virtual std::optional<JointCommandSample> take_second_intake() { return std::nullopt; }
  // Without the input lock: a sample written; the receive thread's turn for up to `for_at_most`
  // (listener delivery); waiting until a command may be there (waitset delivery).
  virtual void write(const PlantSample& s) = 0;
  virtual void deliver_inputs(std::chrono::milliseconds for_at_most) = 0;
  virtual void wait_for_command(std::chrono::nanoseconds at_most) = 0;
};

class PlantTickServer {
 public:
  using Clock = std::chrono::steady_clock;
  // `seconds`: the stage's clock (the service's steady seconds); `listener`: commands arrive
  // through on_commands() in the transport's receive thread.
  PlantTickServer(const PlantServiceConfig& config, PlantStage& stage, PlantTransport& io, std::function<double()> seconds, bool listener);

  // Serves ticks until `stopped()` or max_seconds (0: no limit); joins the backup thread.
  void run(double max_seconds, const std::function<bool()>& stopped);
  // The receive thread's handler (under the input lock): real time, commands to the arbiter;
  // lockstep, an answer steps the plant and the next sample goes out.
  void on_commands();
  // Under the input lock: the stage's next sample written now.
  void publish();

  // What the plant did, for its last log line: steps, late commands, misses, damping, source
  // switches, stance waits, redundancy, anticipation, and in real time the backup's share.
  std::string summary() const;

  std::uint64_t samples_out() const { return samples_out_; }  // under the input lock
  std::uint64_t deadline_misses() const { return schedule_.misses(); }
  std::uint64_t ticks_by_primary() const { return schedule_.ticks_by_primary(); }
  std::uint64_t ticks_by_backup() const { return schedule_.ticks_by_backup(); }
  std::uint64_t stance_waits() const { return stance_waits_; }
  std::uint64_t stance_waits_expired() const { return stance_waits_expired_; }

 private:
  template <class Running>
  void serve_ticks(TickServer who, const Running& running);
  void serve_tick();
  void wait_for_stance_answer(std::unique_lock<std::mutex>& lock);
  template <class Running>
  void serve_backup(const Running& running);
  void offer_commands();
  void offer_second_intake();
  void answer_commands();
  bool wait_lockstep_answer(const std::function<bool()>& stopped);
  PlantSample next_sample();

  const PlantServiceConfig& cfg_;
  PlantStage& stage_;
  PlantTransport& io_;
  std::function<double()> seconds_;
  bool listener_;
  BackedUpTickSchedule schedule_;
  std::mutex tick_mutex_;  // one tick at a time, whichever thread serves it
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{false};  // the clock: set under tick_mutex_
  Clock::time_point published_at_{};
  std::uint64_t samples_out_ = 0;
  std::uint64_t stance_waits_ = 0, stance_waits_expired_ = 0;  // first ticks of a stance that waited for their answer; in vain
};

}  // namespace pivot
