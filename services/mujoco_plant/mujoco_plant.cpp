// pivot_mujoco_plant: the biped in MuJoCo as a DDS service, written against docs/hardware.md and
// the IDL alone (no Pivot library, no Pivot header beyond the generated messages): it is the test
// of that document. Publishes SensorState (1 kHz), GroundTruth, ServiceStatus; subscribes
// JointCommand (partition `primary`), SimControl, EStop. Wiring only: what it applies is
// CommandGate, the stance StanceTracker, the physics MujocoBiped.
#include <CLI/CLI.hpp>
#include <dds/dds.h>
#include <dirent.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cerrno>
#include <cmath>
#include <random>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "EStop.h"
#include "GroundTruth.h"
#include "JointCommand.h"
#include "SensorState.h"
#include "ServiceStatus.h"
#include "SimControl.h"
#include "command_gate.hpp"
#include "mujoco_biped.hpp"
#include "push_request.hpp"
#include "stance_tracker.hpp"

namespace {

using namespace pivot::mujoco;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
std::string g_name = "plant";

template <typename... A>
void log_line(const char* level, const A&... a) {
  char stamp[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  std::string line;
  ((line += a), ...);
  std::fprintf(stderr, "%s %s %s %s\n", stamp, g_name.c_str(), level, line.c_str());
}
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string num(std::uint64_t v) { return std::to_string(v); }

std::int64_t ns_of(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

struct Options {
  std::string model, initial = "walking", clock = "realtime";
  int seed = -1;  // >= 0: the start's joint velocities perturbed +-10 % (MujocoBiped::perturb_joint_velocities)
  int domain = 0;
  double duration_s = 0;
  double rate_hz = 1000;
  double stance_grace_s = 0.0009;  // docs/hardware.md: wait this long at an impact for its answer
  double resend_s = 0.05;          // lockstep: re-publish an unanswered sample
  double min_torso_height = 0.45;  // a fall [m]
  double status_period_s = 0.5;
  double touchdown_force = 30;  // [N]
  double min_stance_s = 0.12;   // a touchdown counts this far into the stance (estimator.yaml's min_stance_s) [s]
  int cpu = 0;                  // the tick's core (the chain's, docs/hardware.md); -1: not pinned
  GateConfig gate;
  PushLimits push;
};

// DDS Security: the standard plugin properties on the participant (docs/security.md, "A hardware
// driver's identity"); the keystore layout is `deploy/pivot keys`'.
bool set_security(dds_qos_t* qos) {
  const char* id = std::getenv("PIVOT_IDENTITY");
  const char* keys = std::getenv("PIVOT_KEYS");
  if (!id || !*id) return false;
  if (!keys || !*keys) throw std::runtime_error("PIVOT_IDENTITY is set but PIVOT_KEYS (the keystore) is not");
  const std::string k = keys, me = k + "/identities/" + id;
  if (access(me.c_str(), R_OK) != 0) throw std::runtime_error("no identity '" + std::string(id) + "' in the keystore " + k);
  const std::string dir = PIVOT_DDS_SECURITY_PLUGIN_DIR;
  const auto plugin = [&](const std::string& p, const char* lib, const char* init, const char* fini) {
    dds_qset_prop(qos, (p + ".library.path").c_str(), (dir + "/" + lib).c_str());
    dds_qset_prop(qos, (p + ".library.init").c_str(), init);
    dds_qset_prop(qos, (p + ".library.finalize").c_str(), fini);
  };
  plugin("dds.sec.auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication");
  plugin("dds.sec.access", "libdds_security_ac.so", "init_access_control", "finalize_access_control");
  plugin("dds.sec.crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", ("file:" + k + "/ca/identity_ca.pem").c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", ("file:" + me + "/cert.pem").c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", ("file:" + me + "/key.pem").c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", ("file:" + k + "/ca/permissions_ca.pem").c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", ("file:" + k + "/governance.p7s").c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", ("file:" + me + "/permissions.p7s").c_str());
  if (access((k + "/ca/crl.pem").c_str(), R_OK) == 0)
    dds_qset_prop(qos, "org.eclipse.cyclonedds.sec.auth.crl", ("file:" + k + "/ca/crl.pem").c_str());
  log_line("INFO", "DDS Security: identity '", id, "' of ", k);
  return true;
}

dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string(what) + ": " + dds_strretcode(e));
  return e;
}

// QoS of docs/hardware.md's table (docs/architecture.md).
dds_qos_t* stream_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}
dds_qos_t* command_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(500));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q, 64, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

class MujocoPlant {
 public:
  MujocoPlant(const Options& o)
      : o_(o), biped_(o.model), gate_(o.gate), tracker_(o.touchdown_force, static_cast<unsigned>(std::lround(o.min_stance_s * o.rate_hz))) {
    if (!reset(o.initial)) throw std::runtime_error("the MJCF has no keyframe '" + o.initial + "'");
    if (o.seed >= 0) {
      // Draws from the seed until the start keeps the keyframe's contacts (the stance foot down,
      // the other not): the estimator takes its first stance from them.
      std::mt19937 draws(static_cast<unsigned>(o.seed));
      for (int attempt = 0;; ++attempt) {
        if (attempt == 20)
          throw std::runtime_error("no perturbed start of --seed " + std::to_string(o.seed) + " keeps one foot in contact");
        reset(o.initial);
        biped_.perturb_joint_velocities(draws(), 0.1, tracker_.stance());
        pivot_msg_SensorState s{};
        biped_.sense(s);
        const int stance = tracker_.stance();
        if (s.foot_contact[stance] && !s.foot_contact[1 - stance]) break;
      }
    }
    dds_qos_t* pq = dds_create_qos();
    const bool secure = set_security(pq);
    if (!secure) {
      const char* insecure = std::getenv("PIVOT_INSECURE");
      if (!insecure || std::string(insecure) != "1")
        throw std::runtime_error("no DDS Security identity: set PIVOT_IDENTITY and PIVOT_KEYS, or run with --insecure (docs/security.md)");
      log_line("WARN", "INSECURE: DDS Security is off: any program on domain ", std::to_string(o.domain), " can command the joints");
    }
    participant_ = check(dds_create_participant(o.domain, pq, nullptr), "create participant");
    dds_delete_qos(pq);
    dds_qos_t* sq = stream_qos();
    dds_qos_t* cq = command_qos();
    dds_qos_t* stq = dds_create_qos();
    dds_qset_reliability(stq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(stq, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(stq, DDS_DURABILITY_TRANSIENT_LOCAL);
    const dds_entity_t t_sensor = check(dds_create_topic(participant_, &pivot_msg_SensorState_desc, "SensorState", sq, nullptr), "topic");
    const dds_entity_t t_truth = check(dds_create_topic(participant_, &pivot_msg_GroundTruth_desc, "GroundTruth", sq, nullptr), "topic");
    const dds_entity_t t_command =
        check(dds_create_topic(participant_, &pivot_msg_JointCommand_desc, "JointCommand", sq, nullptr), "topic");
    const dds_entity_t t_control = check(dds_create_topic(participant_, &pivot_msg_SimControl_desc, "SimControl", cq, nullptr), "topic");
    const dds_entity_t t_estop = check(dds_create_topic(participant_, &pivot_msg_EStop_desc, "EStop", cq, nullptr), "topic");
    const dds_entity_t t_status =
        check(dds_create_topic(participant_, &pivot_msg_ServiceStatus_desc, "ServiceStatus", stq, nullptr), "topic");
    w_sensor_ = check(dds_create_writer(participant_, t_sensor, sq, nullptr), "SensorState writer");
    w_truth_ = check(dds_create_writer(participant_, t_truth, sq, nullptr), "GroundTruth writer");
    // The heartbeat in the partition named like the service; JointCommand from `primary` only.
    const char* self[] = {g_name.c_str()};
    dds_qset_partition(stq, 1, self);
    w_status_ = check(dds_create_writer(participant_, t_status, stq, nullptr), "ServiceStatus writer");
    dds_qos_t* rq = stream_qos();
    const char* primary[] = {"primary"};
    dds_qset_partition(rq, 1, primary);
    dds_qset_ownership(rq, DDS_OWNERSHIP_SHARED);
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, [](dds_entity_t r, void* self) { static_cast<MujocoPlant*>(self)->on_commands(r); });
    r_command_ = check(dds_create_reader(participant_, t_command, rq, l), "JointCommand reader");
    dds_delete_listener(l);
    r_control_ = check(dds_create_reader(participant_, t_control, cq, nullptr), "SimControl reader");
    r_estop_ = check(dds_create_reader(participant_, t_estop, cq, nullptr), "EStop reader");
    for (dds_qos_t* q : {sq, cq, stq, rq}) dds_delete_qos(q);
  }
  ~MujocoPlant() { dds_delete(participant_); }

  int run() {
    realtime_ = o_.clock == "realtime";
    log_line("INFO", "running: MuJoCo plant (", o_.model, "), ", realtime_ ? "realtime" : "lockstep", " clock, ", num(o_.rate_hz),
             " Hz, domain ", std::to_string(o_.domain), ", keyframe '", o_.initial, "'",
             o_.seed >= 0 ? " perturbed (seed " + std::to_string(o_.seed) + ")" : std::string(), ", stance ",
             tracker_.stance() ? "left" : "right");
    set_realtime_priority();
    const auto start = Clock::now();
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o_.rate_hz));
    auto next = Clock::now() + period;
    {
      const std::lock_guard lock(mutex_);
      publish();
    }
    while (!g_stop && !(o_.duration_s > 0 && Clock::now() - start > std::chrono::duration<double>(o_.duration_s))) {
      take_controls();
      heartbeat();
      if (paused_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        next = Clock::now() + period;
        continue;
      }
      std::unique_lock lock(mutex_);
      if (realtime_) {
        lock.unlock();
        std::this_thread::sleep_until(next);
        lock.lock();
        // The first tick of a stance waits up to the grace for the answer to its first sample.
        if (seq_ == stance_first_seq_ && gate_.newest_answered() && !gate_.answers_current_stance()) {
          ++stance_waits_;
          answered_.wait_until(lock, next + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o_.stance_grace_s)),
                               [&] { return gate_.answers_current_stance(); });
        }
        next += period;
        if (Clock::now() > next + 2 * period) {
          ++deadline_misses_;
          next = Clock::now() + period;
        }
      } else {
        const auto resend_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o_.resend_s));
        if (!answered_.wait_until(lock, resend_at, [&] { return lockstep_answered(); })) {
          publish();  // unanswered: the controller may have joined late
          continue;
        }
      }
      tick();
    }
    const std::lock_guard lock(mutex_);
    write_status(pivot_msg_STATE_STOPPING);
    const GateCounters& c = gate_.counters();
    // A fallen walk is reported where it fell: after the fall its feet chatter (each contact a step
    // to the tracker) and an unstable simulation restarts MuJoCo's clock.
    const std::string end =
        fallen_ ? "fallen at step " + num(std::uint64_t{fall_step_}) + " (" + num(fall_time_) + " s): " + fall_reason_ : "standing";
    log_line("INFO", "stopped after ", num(std::uint64_t{tracker_.step_index()}), " steps (", num(sim_seconds_), " s simulated), ", end,
             "; ", num(c.accepted), " commands obeyed, ", num(c.rejected), " rejected, ", num(c.clamped), " clamped, ", num(late_ticks_),
             " ticks stepped before their command arrived, ", num(c.fallback_ticks), " damping ticks, ", num(c.impact_answer_ticks),
             " driven by an anticipated impact answer, ", num(deadline_misses_), " deadline misses, ", num(stance_waits_),
             " impacts waited for; stance foot slip ", num(slip_m_), " m");
    return 0;
  }

 private:
  // The sample due has its answer; in lockstep a rejected answer also ends the wait (the tick
  // goes on with what the gate holds, as for a late controller).
  bool answered() const { return gate_.newest_answered() && *gate_.newest_answered() >= seq_; }
  bool lockstep_answered() const { return answered() || rejected_answer_seq_ == seq_; }

  bool reset(const std::string& name) {
    if (!biped_.reset(name)) return false;
    // The stance of a keyframe: the foot at rest on the ground (the other is lifting or above it).
    const auto speed = [&](int k) {
      const FootReading& f = biped_.foot(k);
      return std::hypot(f.velocity[0], f.velocity[1], f.velocity[2]) + 100 * f.point[2];
    };
    const int stance = speed(1) < speed(0) - 1e-9 ? 1 : 0;
    tracker_.reset(stance);
    gate_.clear();
    stance_first_seq_ = seq_;
    gate_.new_stance(seq_);
    fallen_ = false;
    unstable_ = false;
    fall_reason_.clear();
    sim_seconds_ = 0;
    push_until_ = -1;
    biped_.clear_push();
    return true;
  }

  void on_commands(dds_entity_t reader) {
    const std::int64_t received = ns_of(CLOCK_REALTIME);
    pivot_msg_JointCommand buf[8];
    void* ptrs[8];
    dds_sample_info_t info[8];
    for (int i = 0; i < 8; ++i) ptrs[i] = &buf[i];
    const std::lock_guard lock(mutex_);
    for (;;) {
      const dds_return_t n = dds_take(reader, ptrs, info, 8, 8);
      if (n <= 0) break;
      for (int i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        ++messages_in_;
        if (!gate_.offer(buf[i])) {
          if (gate_.counters().rejected > rejected_seen_) rejected_answer_seq_ = buf[i].sensor_seq;
          rejected_seen_ = gate_.counters().rejected;
          if (gate_.last_error() != last_logged_error_) log_line("WARN", last_logged_error_ = gate_.last_error());
          continue;
        }
        if (receipt_count_ < 4)
          receipts_[receipt_count_++] = {buf[i].sensor_seq, received};
        else
          ++receipts_dropped_;
      }
    }
    answered_.notify_all();
  }

  void take_controls() {
    pivot_msg_SimControl c;
    void* p = &c;
    dds_sample_info_t info;
    for (int k = 0; k < 8 && dds_take(r_control_, &p, &info, 1, 1) > 0; ++k) {
      if (!info.valid_data) continue;
      const std::lock_guard lock(mutex_);
      ++messages_in_;
      switch (c.command) {
        case pivot_msg_SIM_RESET: {
          const std::string name =
              c.initial_state[0] ? std::string(c.initial_state, strnlen(c.initial_state, sizeof c.initial_state)) : o_.initial;
          if (!reset(name)) {
            reject("SimControl reset: no keyframe '" + name + "'");
            break;
          }
          log_line("INFO", "reset to keyframe '", name, "'");
          publish();
          break;
        }
        case pivot_msg_SIM_PAUSE: paused_ = true; break;
        case pivot_msg_SIM_RESUME: paused_ = false; break;
        case pivot_msg_SIM_PUSH: {
          const std::string why = push_refusal(c, o_.push);
          if (!why.empty()) {
            reject("SimControl " + why);
            break;
          }
          const double f[3] = {c.push_force.x, c.push_force.y, c.push_force.z};
          biped_.set_push(c.push_body, f);
          push_until_ = biped_.time() + c.push_duration;
          log_line("INFO", "push ", num(f[0]), " ", num(f[1]), " ", num(f[2]), " N for ", num(c.push_duration), " s on body ",
                   std::to_string(c.push_body));
          break;
        }
        case pivot_msg_SIM_SET_CLOCK:
          realtime_ = c.clock_mode == pivot_msg_CLOCK_REALTIME;
          log_line("INFO", "clock: ", realtime_ ? "realtime" : "lockstep");
          break;
        default: reject("SimControl: unknown command " + std::to_string(static_cast<int>(c.command)));
      }
    }
    pivot_msg_EStop e;
    p = &e;
    while (dds_take(r_estop_, &p, &info, 1, 1) > 0) {
      if (!info.valid_data) continue;
      const std::lock_guard lock(mutex_);
      ++messages_in_;
      if (e.engage != gate_.estopped())
        log_line("WARN", e.engage ? "E-STOP engaged" : "e-stop released", " by '",
                 std::string(e.sender, strnlen(e.sender, sizeof e.sender)),
                 "': ", std::string(e.reason, strnlen(e.reason, sizeof e.reason)));
      gate_.set_estop(e.engage);
    }
  }

  void reject(const std::string& why) {
    ++rejected_other_;
    last_error_ = why;
    log_line("WARN", why);
  }

  // One physics tick on the torques the gate gives for the last published sample; then the
  // next sample. Called with mutex_ held.
  void tick() {
    if (!gate_.newest_answered()) {  // no command yet since the start or a reset: the robot is held
      ++seq_;
      stance_first_seq_ = seq_;
      gate_.new_stance(seq_);
      publish();
      return;
    }
    if (!answered()) ++late_ticks_;
    const TickTorques t = gate_.decide(seq_, biped_.joint_velocity());
    if (t.fallback) fallback_in_period_ = true;
    applied_ = t.torque;
    if (push_until_ >= 0 && biped_.time() >= push_until_) {
      biped_.clear_push();
      push_until_ = -1;
    }
    if (!unstable_) {
      if (biped_.step(t.torque, 1.0 / o_.rate_hz)) {
        sim_seconds_ += 1.0 / o_.rate_hz;
      } else {
        unstable_ = true;  // MuJoCo reset its data: the robot is held where it is until a SimControl reset
        log_line("WARN", "MuJoCo found the simulation unstable at step ", std::to_string(tracker_.step_index()),
                 fallen_ ? " (after the fall)" : "", ": held until a reset");
        if (!fallen_) fall("MuJoCo: simulation unstable");
      }
    }
    ++seq_;
    bool contact[2];
    double force[2];
    for (int k = 0; k < 2; ++k) {
      contact[k] = biped_.foot(k).contact;
      force[k] = std::max(0.0, biped_.foot(k).normal_force());
    }
    if (tracker_.update(contact, force)) {
      stance_first_seq_ = seq_;
      gate_.new_stance(seq_);
    }
    const FootReading& f = biped_.foot(tracker_.stance());
    if (f.contact) slip_m_ += std::hypot(f.velocity[0], f.velocity[1]) / o_.rate_hz;
    if (!fallen_ && biped_.torso_height() < o_.min_torso_height) fall("torso COM below " + num(o_.min_torso_height) + " m");
    ++ticks_in_period_;
    publish();
  }

  void fall(const std::string& reason) {
    fallen_ = true;
    fall_reason_ = reason;
    fall_step_ = tracker_.step_index();
    fall_time_ = sim_seconds_;
    log_line("WARN", "fallen at step ", std::to_string(fall_step_), ": ", fall_reason_);
  }

  void publish() {
    pivot_msg_SensorState s{};
    s.seq = seq_;
    s.stamp_ns = std::llround(biped_.time() * 1e9);  // the plant clock: simulated time, as the ODE plant (docs/messages.md)
    biped_.sense(s);
    if (dds_write(w_sensor_, &s) == DDS_RETCODE_OK) ++messages_out_;
    pivot_msg_GroundTruth g{};
    g.seq = seq_;
    g.stamp_ns = s.stamp_ns;
    g.sim_time = biped_.time();
    g.stance = tracker_.stance() ? pivot_msg_LEG_LEFT : pivot_msg_LEG_RIGHT;
    g.step_index = tracker_.step_index();
    biped_.truth(g, tracker_.stance());
    for (int j = 0; j < 6; ++j) g.applied_torque[j] = applied_[j];
    const GateCounters& c = gate_.counters();
    g.clamped_commands = c.clamped;
    g.rejected_commands = c.rejected;
    g.fallen = fallen_;
    std::snprintf(g.fall_reason, sizeof g.fall_reason, "%s", fall_reason_.c_str());
    for (int i = 0; i < receipt_count_; ++i) g.command_receipts[i] = receipts_[i];
    g.command_receipt_count = static_cast<std::uint8_t>(receipt_count_);
    g.command_receipts_dropped = receipts_dropped_;
    receipt_count_ = 0;
    g.late_command_ticks = late_ticks_;
    std::snprintf(g.command_source, sizeof g.command_source, "%s", gate_.owner().c_str());
    g.damping_ticks = c.fallback_ticks;
    g.estopped = gate_.estopped();
    std::snprintf(g.contact_model, sizeof g.contact_model, "mujoco");
    if (dds_write(w_truth_, &g) == DDS_RETCODE_OK) ++messages_out_;
  }

  void heartbeat() {
    const auto now = Clock::now();
    if (now - last_status_ < std::chrono::duration<double>(o_.status_period_s)) return;
    const std::lock_guard lock(mutex_);
    const bool degraded = gate_.estopped() || fallback_in_period_ || fallen_;
    write_status(degraded ? pivot_msg_STATE_DEGRADED : pivot_msg_STATE_RUNNING);
    fallback_in_period_ = false;
  }

  void write_status(pivot_msg_ServiceState state) {
    const auto now = Clock::now();
    pivot_msg_ServiceStatus st{};
    std::snprintf(st.name, sizeof st.name, "%s", g_name.c_str());
    st.pid = getpid();
    st.state = state;
    st.stamp_ns = ns_of(CLOCK_REALTIME);
    st.uptime_s = std::chrono::duration<double>(now - started_).count();
    const double dt = std::chrono::duration<double>(now - last_status_).count();
    st.loop_rate_hz = dt > 0 && last_status_ != Clock::time_point{} ? ticks_in_period_ / dt : 0;
    ticks_in_period_ = 0;
    last_status_ = now;
    st.messages_in = messages_in_;
    st.messages_out = messages_out_;
    const GateCounters& c = gate_.counters();
    st.rejected = c.rejected + rejected_other_;
    st.deadline_misses = deadline_misses_;
    st.fallbacks = c.fallback_ticks + c.estop_ticks;
    dds_subscription_matched_status_t m{};
    if (dds_get_subscription_matched_status(r_command_, &m) == DDS_RETCODE_OK) st.input_writers = m.current_count;
    const std::string err = gate_.estopped() ? "e-stop engaged" : !last_error_.empty() ? last_error_ : gate_.last_error();
    std::snprintf(st.last_error, sizeof st.last_error, "%s", err.c_str());
    dds_write(w_status_, &st);
  }

  // docs/hardware.md: the tick above every controller stage on its core (SCHED_FIFO 88, on the
  // chain's core), Cyclone's receive threads above it (90), memory locked. Refused: logged.
  void set_realtime_priority() {
    if (const char* p = std::getenv("PIVOT_PLACEMENT"); p && std::string(p) == "off") return;
    if (o_.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(o_.cpu, &set);
      if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0)
        log_line("WARN", "cannot pin the tick to CPU ", std::to_string(o_.cpu));
    }
    sched_param sp{};
    sp.sched_priority = 88;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
      log_line("WARN", "SCHED_FIFO 88 not permitted: the tick runs at the normal priority");
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) log_line("WARN", "mlockall not permitted");
    // The receive threads name themselves once they run.
    int raised = 0;
    for (int attempt = 0; attempt < 50 && raised == 0; ++attempt) {
      raised = raise_receive_threads(90);
      if (raised == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    log_line(raised > 0 ? "INFO" : "WARN", "tick at SCHED_FIFO 88 on CPU ", std::to_string(o_.cpu), ", ", std::to_string(raised),
             " DDS receive threads at SCHED_FIFO 90");
  }

  static int raise_receive_threads(int priority) {
    int raised = 0;
    DIR* dir = opendir("/proc/self/task");
    if (!dir) return 0;
    while (dirent* e = readdir(dir)) {
      if (e->d_name[0] == '.') continue;
      std::FILE* f = std::fopen(("/proc/self/task/" + std::string(e->d_name) + "/comm").c_str(), "r");
      if (!f) continue;
      char comm[32] = "";
      const bool read = std::fgets(comm, sizeof comm, f) != nullptr;
      std::fclose(f);
      if (!read) continue;
      comm[strcspn(comm, "\n")] = 0;
      const std::string name = comm;
      if (name != "recv" && name != "recvUC" && name != "recvMC") continue;
      sched_param sp{};
      sp.sched_priority = priority;
      if (sched_setscheduler(static_cast<pid_t>(std::strtol(e->d_name, nullptr, 10)), SCHED_FIFO, &sp) == 0) ++raised;
    }
    closedir(dir);
    return raised;
  }

  Options o_;
  MujocoBiped biped_;
  CommandGate gate_;
  StanceTracker tracker_;
  dds_entity_t participant_ = 0, w_sensor_ = 0, w_truth_ = 0, w_status_ = 0, r_command_ = 0, r_control_ = 0, r_estop_ = 0;
  std::mutex mutex_;  // the gate, the receipts, the physics: the receive thread and the tick
  std::condition_variable answered_;
  std::uint64_t seq_ = 0, stance_first_seq_ = 0, rejected_answer_seq_ = ~std::uint64_t{0}, rejected_seen_ = 0;
  Torques applied_{};
  bool realtime_ = true, paused_ = false, fallen_ = false, unstable_ = false, fallback_in_period_ = false;
  std::string fall_reason_, last_error_, last_logged_error_;
  double sim_seconds_ = 0;  // simulated since the start or the last reset (MuJoCo's own clock restarts when unstable)
  unsigned fall_step_ = 0;  // where and when it fell
  double fall_time_ = 0;
  double push_until_ = -1, slip_m_ = 0;
  pivot_msg_CommandReceipt receipts_[4]{};
  int receipt_count_ = 0;
  std::uint64_t receipts_dropped_ = 0, late_ticks_ = 0, deadline_misses_ = 0, stance_waits_ = 0, rejected_other_ = 0;
  std::uint64_t messages_in_ = 0, messages_out_ = 0, ticks_in_period_ = 0;
  Clock::time_point started_ = Clock::now(), last_status_{};
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  // The command line on CLI11 (Debian's libcli11-dev), with Pivot's rule: bad line, exit 2.
  CLI::App app(
      "The biped in MuJoCo on DDS (docs/hardware.md). DDS Security from PIVOT_IDENTITY and PIVOT_KEYS (the keystore); "
      "--insecure (PIVOT_INSECURE=1) joins unsecured.",
      "pivot_mujoco_plant");
  const auto whole = [](long lo, long hi) {
    return CLI::Validator(
        [lo, hi](std::string& v) -> std::string {
          char* end = nullptr;
          errno = 0;
          const long n = std::strtol(v.c_str(), &end, 10);
          if (v.empty() || *end || errno || n < lo || n > hi)
            return "'" + v + "' is not a whole number in " + std::to_string(lo) + ".." + std::to_string(hi);
          return {};
        },
        std::to_string(lo) + ".." + std::to_string(hi));
  };
  bool insecure = false;
  app.add_option("--model", o.model, "the MJCF (build/share/pivot_biped.xml, deploy/pivot mjcf)")->required();
  app.add_option("--clock", o.clock, "realtime | lockstep")->check(CLI::IsMember({"realtime", "lockstep"}))->capture_default_str();
  app.add_option("--initial", o.initial, "the keyframe to start from")->capture_default_str();
  app.add_option("--seed", o.seed, "perturbs the start: joint velocities +-10 % (-1: the keyframe as it is)")
      ->check(CLI::Range(-1, 1000000))
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id (default $PIVOT_DOMAIN or 0)")->check(whole(0, 232))->envname("PIVOT_DOMAIN");
  app.add_option("--name", g_name, "the ServiceStatus name (1..32 characters)")
      ->check([](const std::string& n) { return n.empty() || n.size() > 32 ? std::string("1..32 characters") : std::string(); })
      ->capture_default_str();
  app.add_option("--max-seconds", o.duration_s, "stop after this long (0: until stopped)")->check([](const std::string& v) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    return v.empty() || *end || !std::isfinite(d) || d < 0 ? "'" + v + "' is not a finite number >= 0" : std::string();
  });
  app.add_option("--min-stance-s", o.min_stance_s,
                 "a touchdown of the swing foot counts only this far into the stance, as the estimator's min_stance_s [s]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--cpu", o.cpu, "the tick's core (-1: not pinned)")->check(whole(-1, 1023))->capture_default_str();
  app.add_flag("--insecure", insecure, "join unsecured (DDS Security off)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "pivot_mujoco_plant: %s\n(pivot_mujoco_plant --help lists the options)\n", e.what());
    return 2;
  }
  if (insecure) setenv("PIVOT_INSECURE", "1", 1);
  // MuJoCo's warnings to the log, not to a MUJOCO_LOG.TXT in the working folder.
  mju_user_warning = [](const char* msg) { log_line("WARN", "MuJoCo: ", msg); };
  if (!std::getenv("CYCLONEDDS_URI")) setenv("CYCLONEDDS_URI", "file://" PIVOT_DEFAULT_DDS_CONFIG, 1);  // loopback only
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  try {
    MujocoPlant plant(o);
    return plant.run();
  } catch (const std::exception& e) {
    log_line("ERROR", e.what());
    return 1;
  }
}
