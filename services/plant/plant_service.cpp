// The ODE plant as a DDS service: subscribes JointCommand and SimControl, publishes
// SensorState, GroundTruth and ServiceStatus (docs/architecture.md, docs/messages.md).
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "GroundTruth.h"
#include "JointCommand.h"
#include "SensorState.h"
#include "SimControl.h"
#include "command_check.hpp"
#include "pivot/config/load.hpp"
#include "pivot/dds/ownership.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/log.hpp"
#include "pivot/plant/plant.hpp"

namespace {

using namespace pivot;
using Clock = std::chrono::steady_clock;
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

enum class ClockMode { Realtime, Lockstep };

struct ServiceConfig {
  std::string name = "plant";
  int domain = 0;
  double status_period_s = 0.5;
  std::string robot = "robot.yaml";
  std::string initial_states = "initial_states.yaml";
  std::string initial_state = "walking";
  ClockMode clock = ClockMode::Realtime;
  PlantEngine engine = PlantEngine::Ode;
  double command_timeout_s = 0.02;
  double damping_gain = 10.0;
  double reject_factor = 4.0;
  double lockstep_resend_s = 0.05;
  PlantConfig physics;
};

ClockMode parse_clock(const std::string& s) {
  if (s == "realtime") return ClockMode::Realtime;
  if (s == "lockstep") return ClockMode::Lockstep;
  throw ConfigError("clock must be 'realtime' or 'lockstep', got '" + s + "'");
}

PlantEngine parse_engine(const std::string& s) {
  if (s == "ode") return PlantEngine::Ode;
  if (s == "model") return PlantEngine::Model;
  throw ConfigError("engine must be 'ode' or 'model', got '" + s + "'");
}

ServiceConfig load_service_config(const std::string& path) {
  const YamlReader r = YamlReader::from_file(path);
  r.only_keys({"service", "robot", "initial_states", "initial_state", "clock", "engine", "command_timeout_s",
               "damping_gain", "reject_factor", "lockstep_resend_s", "physics"});
  ServiceConfig c;
  const ServiceSection service = load_service_section(r, c.name);
  c.name = service.name;
  c.domain = service.domain;
  c.status_period_s = service.status_period_s;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  auto rel = [&](const std::string& p) { return std::filesystem::path(p).is_absolute() ? p : (dir / p).string(); };
  c.robot = rel(r.text("robot", c.robot));
  c.initial_states = rel(r.text("initial_states", c.initial_states));
  c.initial_state = r.text("initial_state", c.initial_state);
  c.clock = parse_clock(r.text("clock", "realtime"));
  c.engine = parse_engine(r.text("engine", "ode"));
  c.command_timeout_s = r.number("command_timeout_s", c.command_timeout_s);
  c.damping_gain = r.number("damping_gain", c.damping_gain);
  c.reject_factor = r.number("reject_factor", c.reject_factor);
  c.lockstep_resend_s = r.number("lockstep_resend_s", c.lockstep_resend_s);
  if (c.command_timeout_s <= 0) r.fail("command_timeout_s", "must be > 0");
  if (c.damping_gain < 0) r.fail("damping_gain", "must be >= 0");
  if (c.reject_factor < 1) r.fail("reject_factor", "must be >= 1");
  if (c.lockstep_resend_s <= 0) r.fail("lockstep_resend_s", "must be > 0");
  if (r.has("physics")) c.physics = load_plant_config(r.child("physics"));
  return c;
}

void usage() {
  std::cerr << "usage: pivot_plant [--config FILE] [--domain N] [--clock realtime|lockstep] [--initial NAME]\n"
               "                   [--engine ode|model] [--max-seconds S] [--noise-seed N]\n"
               "  The ODE plant service. Defaults from deploy/config/plant.yaml.\n";
}

void fill_vec(pivot_msg_Vector3& v, const Eigen::Vector3d& e) { v.x = e.x(); v.y = e.y(); v.z = e.z(); }

class PlantService {
 public:
  PlantService(const ServiceConfig& cfg, const BipedModel& model, InitialStates states)
      : cfg_(cfg), model_(model), states_(std::move(states)), plant_owner_(make_plant(cfg.engine, model, cfg.physics)),
        plant_(*plant_owner_), participant_(cfg.domain),
        t_sensor_(participant_, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream()),
        t_truth_(participant_, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream()),
        t_command_(participant_, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream()),
        t_control_(participant_, &pivot_msg_SimControl_desc, "SimControl", dds::qos::command()),
        w_sensor_(participant_, t_sensor_, dds::qos::stream()),
        w_truth_(participant_, t_truth_, dds::qos::stream()),
        r_command_(participant_, t_command_, dds::qos::command_stream_reader()),
        r_control_(participant_, t_control_, dds::qos::command()),
        status_(participant_, cfg.name, cfg.status_period_s),
        clock_(cfg.clock) {
    reset(cfg.initial_state);
  }

  int run(double max_seconds) {
    log::info("running: ", plant_.engine(), " plant, ", clock_ == ClockMode::Realtime ? "realtime" : "lockstep", " clock, ",
              cfg_.physics.physics_rate_hz, " Hz, domain ", cfg_.domain, ", initial state '", current_state_, "'");
    const auto start = Clock::now();
    const auto dt = std::chrono::nanoseconds(static_cast<long long>(1e9 / cfg_.physics.physics_rate_hz));
    auto next = Clock::now();
    last_command_time_ = Clock::now();
    publish_sample();
    while (!g_stop) {
      if (max_seconds > 0 && Clock::now() - start > std::chrono::duration<double>(max_seconds)) break;
      handle_sim_control();
      heartbeat();
      if (paused_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        next = Clock::now();
        continue;
      }
      JointVector torque;
      if (clock_ == ClockMode::Lockstep) {
        if (!wait_lockstep_command(torque)) continue;
      } else {
        next += dt;
        const auto now = Clock::now();
        if (now > next + dt) {  // woke more than one tick late
          ++counters_.deadline_misses;
          next = now;
        }
        std::this_thread::sleep_until(next);
        torque = realtime_torque();
        if (!have_command_) {  // hold the initial state until the controller is up
          ++seq_;
          publish_sample();
          continue;
        }
      }
      const StepEvents ev = plant_.step(torque);
      ++counters_.loops;
      if (ev.clamped) log_rate_limited("clamp", "commanded torque beyond the limit: clamped");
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
    status_.tick(pivot_msg_STATE_STOPPING, counters_, true);
    log::info("stopped after ", counters_.loops, " steps (", plant_.time(), " s simulated)");
    return 0;
  }

 private:
  void reset(const std::string& name) {
    const auto it = states_.find(name);
    if (it == states_.end()) {
      const std::string err = "unknown initial state '" + name + "'";
      status_.set_error(err);
      log::error(err, "; keeping the current state");
      ++counters_.rejected;
      return;
    }
    StanceFrame f;
    f.stance = it->second.stance;
    plant_.reset(f, it->second.state.q, it->second.state.qd);
    current_state_ = name;
    fall_reported_ = false;
    log::info("reset to initial state '", name, "' (stance ", leg_name(f.stance), ")");
  }

  // Logs `what` now if nothing of this kind was logged in the last second, else counts it and
  // reports the count with the next line of the kind: nothing is dropped silently.
  void log_rate_limited(const std::string& kind, const std::string& what) {
    auto& [last, suppressed] = rate_limit_[kind];
    const auto now = Clock::now();
    if (last == Clock::time_point{} || now - last > std::chrono::seconds(1)) {
      log::warn(what, suppressed ? log::cat(" (+", suppressed, " similar since the last report)") : std::string(),
                " [", counters_.rejected, " rejected, ", plant_.clamped_count(), " clamped in total]");
      last = now;
      suppressed = 0;
    } else {
      ++suppressed;
    }
  }

  // Reads one command; returns true and sets `out` if it is valid.
  bool accept(const pivot_msg_JointCommand& c, JointVector& out) {
    ++counters_.messages_in;
    note_sender(c);
    const plant::CommandVerdict v = plant::check_command(c, model_.params().torque_limit, cfg_.reject_factor);
    if (!v.accepted) {
      ++counters_.rejected;
      const std::string err = std::string("rejected JointCommand from '") + c.sender + "': " + v.reason;
      status_.set_error(err);
      log_rate_limited(v.reason.substr(0, v.reason.find(' ')), err);
      return false;
    }
    const JointReadings j = joint_readings(plant_.bodies());
    switch (c.mode) {
      case pivot_msg_MODE_TORQUE: for (int i = 0; i < 6; ++i) out(i) = c.torque[i]; break;
      case pivot_msg_MODE_DAMPING: out = -(c.damping_gain > 0 ? c.damping_gain : cfg_.damping_gain) * j.velocity; break;
      default: out.setZero();
    }
    return true;
  }

  JointVector damping() const { return -cfg_.damping_gain * joint_readings(plant_.bodies()).velocity; }

  JointVector realtime_torque() {
    while (auto c = r_command_.take()) {
      JointVector t;
      // The watchdog judges a command by the age of the sample it answers, not by when it
      // arrived: a controller answering samples older than the timeout is as good as absent.
      const double age_s = (static_cast<double>(seq_) - static_cast<double>(c->sensor_seq)) / cfg_.physics.physics_rate_hz;
      if (age_s > cfg_.command_timeout_s) {
        ++counters_.messages_in;
        ++stale_commands_;
        ++counters_.rejected;
        const std::string err = "JointCommand for sensor sample " + std::to_string(c->sensor_seq) + " is " +
                                std::to_string(age_s * 1e3) + " ms old (limit " + std::to_string(cfg_.command_timeout_s * 1e3) + " ms)";
        status_.set_error(err);
        log_rate_limited("old", err);
        continue;
      }
      if (accept(*c, t)) {
        latest_ = t;
        latest_sensor_seq_ = c->sensor_seq;
        have_command_ = true;
        last_command_time_ = Clock::now();
      }
    }
    const bool stale = !have_command_ || Clock::now() - last_command_time_ > std::chrono::duration<double>(cfg_.command_timeout_s);
    if (stale) {
      ++counters_.fallbacks;
      if (!in_fallback_ && have_command_) log::warn("commands stale for more than ", cfg_.command_timeout_s, " s: damping");
      in_fallback_ = true;
      return damping();
    }
    // A command computed before the last impact is for the other stance leg: never hold it
    // across the stance switch (the joints it drives swapped roles). Damping until a command
    // for the new stance arrives (normally within the same tick).
    if (have_command_ && latest_sensor_seq_ < stance_first_seq_) {
      ++counters_.fallbacks;
      ++stance_damped_ticks_;
      if (stance_damped_ticks_ == 1 || stance_damped_ticks_ % 1000 == 0)
        log::warn("the newest command is for the previous stance: damping until one for the new stance arrives (",
                  stance_damped_ticks_, " ticks so far)");
      return damping();
    }
    if (in_fallback_) log::info("fresh commands again: torque control");
    in_fallback_ = false;
    return latest_;
  }

  // Lockstep: waits for the command answering seq_; re-publishes the sample if unanswered.
  bool wait_lockstep_command(JointVector& out) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(cfg_.lockstep_resend_s);
    while (!g_stop) {
      while (auto c = r_command_.take()) {
        if (c->sensor_seq != seq_) {  // an answer to an older sample: stale
          ++counters_.messages_in;
          ++stale_commands_;
          continue;
        }
        if (!accept(*c, out)) {
          ++counters_.fallbacks;
          out = damping();  // the answer for this sample is garbage: safe torque, keep going
        }
        return true;
      }
      const auto now = Clock::now();
      if (now >= deadline) {
        if (++unanswered_ % 20 == 1) log::warn("lockstep: no command for sensor sample ", seq_, " yet; waiting");
        publish_sample();
        heartbeat();
        handle_sim_control();
        return false;
      }
      r_command_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now));
    }
    return false;
  }

  void handle_sim_control() {
    while (auto c = r_control_.take()) {
      ++counters_.messages_in;
      switch (c->command) {
        case pivot_msg_SIM_RESET:
          reset(c->initial_state[0] ? std::string(c->initial_state) : current_state_);
          publish_sample();
          break;
        case pivot_msg_SIM_PAUSE: paused_ = true; log::info("paused"); break;
        case pivot_msg_SIM_RESUME: paused_ = false; log::info("resumed"); break;
        case pivot_msg_SIM_PUSH: {
          const Eigen::Vector3d f(c->push_force.x, c->push_force.y, c->push_force.z);
          if (!f.allFinite() || !std::isfinite(c->push_duration) || c->push_duration < 0 || c->push_duration > 10 ||
              static_cast<int>(c->push_body) >= kNumLinks) {
            ++counters_.rejected;
            status_.set_error("rejected SimControl push: bad force, duration or body");
            log::warn("rejected SimControl push: bad force, duration or body");
            break;
          }
          plant_.push(static_cast<int>(c->push_body), f, c->push_duration);
          log::info("push ", f.transpose(), " N on ", physical_link_name(c->push_body), " for ", c->push_duration, " s");
          break;
        }
        case pivot_msg_SIM_SET_CLOCK:
          if (c->clock_mode == pivot_msg_CLOCK_LOCKSTEP || c->clock_mode == pivot_msg_CLOCK_REALTIME) {
            clock_ = c->clock_mode == pivot_msg_CLOCK_LOCKSTEP ? ClockMode::Lockstep : ClockMode::Realtime;
            log::info("clock mode: ", clock_ == ClockMode::Lockstep ? "lockstep" : "realtime");
            break;
          }
          [[fallthrough]];
        default:
          ++counters_.rejected;
          status_.set_error("rejected SimControl: unknown command or clock mode");
          log::warn("rejected SimControl: unknown command or clock mode");
      }
    }
  }

  void heartbeat() {
    check_command_writers();
    const pivot_msg_ServiceState s =
        plant_.fallen() || in_fallback_ || writer_conflict_ ? pivot_msg_STATE_DEGRADED : pivot_msg_STATE_RUNNING;
    status_.tick(s, counters_);
  }

  // A second JointCommand writer of the same ownership strength as the owner makes the owner
  // a matter of GUID order: reported (log, ServiceStatus) until it goes away. Checked at 10 Hz.
  void check_command_writers() {
    const auto now = Clock::now();
    if (now - last_writer_check_ < std::chrono::milliseconds(100)) return;
    last_writer_check_ = now;
    const auto writers = dds::matched_writers(r_command_.get());
    counters_.input_writers = static_cast<std::uint32_t>(writers.size());
    const bool conflict = dds::ambiguous_owner(writers);
    if (conflict && !writer_conflict_) {
      const std::string err = std::to_string(writers.size()) + " JointCommand writers, two of them with the same ownership strength: "
                              "the owner is arbitrary (a second controller on the command topic?)";
      log::error(err);
      status_.set_error(err);
      ++counters_.rejected;
    } else if (!conflict && writer_conflict_) {
      log::info("JointCommand writer conflict resolved: ", writers.size(), " writer(s)");
    }
    writer_conflict_ = conflict;
  }

  // Hot standby: the owner of JointCommand changed (EXCLUSIVE ownership handed the topic to
  // the next-strongest live writer). Logged with the time since the previous owner's last command.
  void note_sender(const pivot_msg_JointCommand& c) {
    const std::string sender = c.sender;
    const auto now = Clock::now();
    if (!last_sender_.empty() && sender != last_sender_) {
      ++counters_.source_switches;
      const double gap_ms = std::chrono::duration<double, std::milli>(now - last_sender_time_).count();
      log::warn("command source switched from '", last_sender_, "' to '", sender, "' ", gap_ms, " ms after the last command of '",
                last_sender_, "'");
      status_.set_error("command source switched from '" + last_sender_ + "' to '" + sender + "' after " +
                        std::to_string(gap_ms) + " ms");
    }
    last_sender_ = sender;
    last_sender_time_ = now;
  }

  void publish_sample() {
    // The plant clock: simulated time (in realtime mode it follows the wall clock).
    const int64_t stamp = std::llround(plant_.time() * 1e9);
    const SensorSample s = plant_.sensors();
    pivot_msg_SensorState m{};
    m.seq = seq_;
    m.stamp_ns = stamp;
    for (int i = 0; i < 6; ++i) {
      m.joint_position[i] = s.joint_position(i);
      m.joint_velocity[i] = s.joint_velocity(i);
      m.joint_torque[i] = s.joint_torque(i);
    }
    m.imu_orientation = {s.imu_orientation.w(), s.imu_orientation.x(), s.imu_orientation.y(), s.imu_orientation.z()};
    fill_vec(m.imu_angular_velocity, s.imu_angular_velocity);
    fill_vec(m.imu_linear_acceleration, s.imu_linear_acceleration);
    for (int k = 0; k < 2; ++k) {
      m.foot_contact[k] = s.foot_contact[k];
      m.foot_normal_force[k] = s.foot_normal_force[k];
    }
    w_sensor_.write(m);

    pivot_msg_GroundTruth g{};
    g.seq = seq_;
    g.stamp_ns = stamp;
    g.sim_time = plant_.time();
    const StanceFrame& f = plant_.frame();
    g.stance = f.stance == Leg::Right ? pivot_msg_LEG_RIGHT : pivot_msg_LEG_LEFT;
    g.step_index = plant_.step_index();
    const RobotBodies b = plant_.bodies();
    const CanonicalState cs = state_from_bodies(f, b);
    for (int i = 0; i < kNumQ; ++i) {
      g.q[i] = cs.q(i);
      g.qd[i] = cs.qd(i);
    }
    Eigen::Vector3d com = Eigen::Vector3d::Zero(), vcom = Eigen::Vector3d::Zero();
    const double masses[kNumLinks] = {model_.params().torso_mass, model_.params().femur_mass, model_.params().tibia_mass,
                                      model_.params().femur_mass, model_.params().tibia_mass};
    for (int l = 0; l < kNumLinks; ++l) {
      fill_vec(g.links[l].position, b[l].p);
      const Eigen::Quaterniond qo(b[l].R);
      g.links[l].orientation = {qo.w(), qo.x(), qo.y(), qo.z()};
      com += masses[l] * b[l].p;
      vcom += masses[l] * b[l].v;
    }
    com /= model_.total_mass();
    vcom /= model_.total_mass();
    fill_vec(g.pivot_position, f.origin);
    g.stance_heading = f.heading;
    fill_vec(g.com_position, com);
    fill_vec(g.com_velocity, vcom);
    fill_vec(g.com_stance, f.point_from_world(com));
    fill_vec(g.com_velocity_stance, f.vector_from_world(vcom));
    fill_vec(g.angular_momentum, model_.angular_momentum<double>(cs.q, cs.qd));
    fill_vec(g.pivot_force, f.vector_from_world(plant_.pivot_force()));
    for (int i = 0; i < 6; ++i) g.applied_torque[i] = plant_.applied_torque()(i);
    g.clamped_commands = plant_.clamped_count();
    g.rejected_commands = counters_.rejected;
    g.fallen = plant_.fallen();
    dds::set_string(g.fall_reason, plant_.fall_reason());
    w_truth_.write(g);
    counters_.messages_out += 2;
  }

  ServiceConfig cfg_;
  const BipedModel& model_;
  InitialStates states_;
  std::unique_ptr<Plant> plant_owner_;
  Plant& plant_;
  dds::Participant participant_;
  dds::Topic t_sensor_, t_truth_, t_command_, t_control_;
  dds::Writer<pivot_msg_SensorState> w_sensor_;
  dds::Writer<pivot_msg_GroundTruth> w_truth_;
  dds::Reader<pivot_msg_JointCommand> r_command_;
  dds::Reader<pivot_msg_SimControl> r_control_;
  dds::StatusPublisher status_;
  dds::ServiceCounters counters_;
  ClockMode clock_;
  std::string current_state_;
  std::uint64_t seq_ = 0;
  std::uint64_t stale_commands_ = 0;
  std::uint64_t latest_sensor_seq_ = 0, stance_first_seq_ = 0, stance_damped_ticks_ = 0;
  Clock::time_point last_writer_check_{}, last_sender_time_{};
  bool writer_conflict_ = false;
  std::string last_sender_;
  std::uint64_t unanswered_ = 0;
  bool paused_ = false;
  bool fall_reported_ = false;
  bool have_command_ = false;
  bool in_fallback_ = false;
  JointVector latest_ = JointVector::Zero();
  Clock::time_point last_command_time_;
  std::map<std::string, std::pair<Clock::time_point, std::uint64_t>> rate_limit_;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace pivot;
  log::service_name() = "plant";
  std::string config = resolve_config("plant.yaml");
  std::optional<int> domain;
  std::optional<std::string> clock, initial, engine;
  double max_seconds = 0;
  std::optional<std::uint64_t> noise_seed;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::cerr << "pivot_plant: " << a << " needs a value\n"; std::exit(2); }
      return argv[++i];
    };
    try {
      if (a == "--config") config = resolve_config(value());
      else if (a == "--domain") domain = std::stoi(value());
      else if (a == "--clock") clock = value();
      else if (a == "--initial") initial = value();
      else if (a == "--engine") engine = value();
      else if (a == "--max-seconds") max_seconds = std::stod(value());
      else if (a == "--noise-seed") noise_seed = std::stoull(value());
      else if (a == "-h" || a == "--help") { usage(); return 0; }
      else { std::cerr << "pivot_plant: unknown argument '" << a << "'\n"; usage(); return 2; }
    } catch (const std::logic_error&) {
      std::cerr << "pivot_plant: bad value for " << a << "\n";
      return 2;
    }
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  try {
    ServiceConfig cfg = load_service_config(config);
    if (domain) cfg.domain = *domain;
    cfg.domain = dds::domain_from_env(cfg.domain);
    if (clock) cfg.clock = parse_clock(*clock);
    if (initial) cfg.initial_state = *initial;
    if (engine) cfg.engine = parse_engine(*engine);
    if (noise_seed) cfg.physics.noise.seed = *noise_seed;
    log::service_name() = cfg.name;
    const BipedModel model(load_robot_parameters(cfg.robot));
    InitialStates states = load_initial_states(cfg.initial_states, model);
    if (!states.count(cfg.initial_state)) throw ConfigError("initial_state '" + cfg.initial_state + "' is not defined in " + cfg.initial_states);
    log::info("DDS config ", dds::ensure_loopback_config());
    PlantService service(cfg, model, std::move(states));
    return service.run(max_seconds);
  } catch (const ConfigError& e) {
    log::error("configuration error: ", e.what());
    return 3;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return 1;
  }
}
