// The plant as a DDS service: subscribes JointCommand, SimControl and EStop, publishes
// SensorState, GroundTruth and ServiceStatus (docs/architecture.md, docs/messages.md). Wiring
// only: what it does with a command or a SimControl is pivot::PlantStage, when and on which
// thread a tick runs pivot::PlantTickServer; this file is their DDS transport.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>

#include "EStop.h"
#include "SimControl.h"
#include "pivot/dds/command_intake.hpp"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/log.hpp"
#include "pivot/plant/command_ring.hpp"
#include "pivot/plant/plant_tick_server.hpp"
#include "pivot/plant/relay_keeper.hpp"
#include "pivot/realtime/sample_handoff.hpp"

extern char** environ;

namespace {

using namespace pivot;

// The second intake (plant.yaml backup_tick.second_intake): the ring, and the relay process
// that fills it from its own receive threads on the backup's core (services/command_relay).
// Started with the plant; when it is started again, and when it is hung, pivot::RelayKeeper
// decides (logged, counted in ServiceStatus.helper_restarts and the plant's last line).
class SecondIntake {
 public:
  // `lanes`: the partitions the relay takes; `error`: ServiceStatus.last_error (a relay's end is
  // shown there and in the live view's table).
  SecondIntake(const PlantServiceConfig& cfg, std::vector<std::string> lanes, std::function<void(const std::string&)> error)
      : cfg_(cfg),
        lanes_(std::move(lanes)),
        error_(std::move(error)),
        ring_(CommandRing::create(cfg.backup_tick.second_intake_records)),
        keeper_(RelayKeeperConfig{cfg.backup_tick.relay_restart_s, cfg.backup_tick.relay_hung_s}) {
    check();
  }
  ~SecondIntake() {
    if (pid_ > 0) kill(pid_, SIGTERM), waitpid(pid_, nullptr, 0);
  }
  std::optional<JointCommandSample> take() { return ring_.pop(); }
  // At every 20th tick: a relay that ended is reaped, a hung one killed, and one started again.
  void check() {
    const double now = static_cast<double>(dds::wall_ns()) * 1e-9;  // the relay beats in wall time
    int status = 0;
    if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) {
      const std::string what =
          "second intake: the relay (pid " + std::to_string(pid_) + ") ended (" +
          (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) : "status " + std::to_string(WEXITSTATUS(status))) +
          "): its lanes' answers only through the plant's own receive threads" + (cfg_.backup_tick.split_lanes ? " (lane a's)" : "") +
          " until it is back (restart " + std::to_string(keeper_.ends() + 1) + ")";
      log::warn(what);
      if (error_) error_(what);
      keeper_.ended(now);
      pid_ = -1;
    }
    switch (keeper_.decide(now, pid_ > 0, static_cast<double>(ring_.heartbeat_ns()) * 1e-9)) {
      case RelayKeeper::Action::Kill: {
        const std::string what = "second intake: the relay (pid " + std::to_string(pid_) + ") gave no heartbeat for " +
                                 log::cat(now - static_cast<double>(ring_.heartbeat_ns()) * 1e-9) + " s: hung, killed";
        log::warn(what);
        if (error_) error_(what);
        kill(pid_, SIGKILL);
        break;
      }
      case RelayKeeper::Action::Start: spawn(now); break;
      case RelayKeeper::Action::None: break;
    }
  }
  std::uint64_t restarts() const { return keeper_.ends(); }
  std::uint64_t dropped() const { return ring_.dropped(); }

 private:
  void spawn(double now) {
    const std::string exe = (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "pivot_command_relay").string();
    std::vector<std::string> args = {exe,
                                     "--ring-fd",
                                     std::to_string(ring_.fd()),
                                     "--cpu",
                                     std::to_string(cfg_.backup_tick.cpu),
                                     "--fifo",
                                     std::to_string(cfg_.placement.receive_fifo_priority),
                                     "--domain",
                                     std::to_string(cfg_.domain)};
    for (const std::string& l : lanes_) args.insert(args.end(), {"--partition", l});
    if (cfg_.placement.lock_memory) args.emplace_back("--lock-memory");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    if (const int e = posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ); e != 0) {
      const std::string what = "second intake: cannot start " + exe + ": " + std::strerror(e);
      // At the start a clear error (backup_tick.second_intake: off runs without it); later the
      // walk goes on with the plant's own intake, and the keeper tries again.
      if (keeper_.ends() == 0 && !started_once_)
        throw std::runtime_error(what + " (plant.yaml backup_tick.second_intake: off runs without it)");
      log::warn(what);
      if (error_) error_(what);
      keeper_.started(now), keeper_.ended(now);
      return;
    }
    started_once_ = true;
    pid_ = pid;
    keeper_.started(now);
    log::info("second intake: relay pid ", pid_, " on core ", cfg_.backup_tick.cpu, ", JointCommand of partition(s) ",
              lanes_.size() == 1 ? lanes_[0] : std::string("primary and standby"));
  }

  const PlantServiceConfig& cfg_;
  std::vector<std::string> lanes_;
  std::function<void(const std::string&)> error_;
  CommandRing ring_;
  RelayKeeper keeper_;
  pid_t pid_ = -1;
  bool started_once_ = false;
};

// With a second intake that splits the lanes, the plant's own receive threads take lane a's
// (the primary partition), the relay lane b's; else both take both.
bool splits_lanes(const PlantServiceConfig& c) {
  return c.backup_tick.cpu >= 0 && c.backup_tick.second_intake && c.backup_tick.split_lanes && !c.lockstep;
}
std::vector<std::string> own_lanes(const PlantServiceConfig& c) {
  if (splits_lanes(c)) return {dds::kPrimaryPartition};
  return {dds::kPrimaryPartition, dds::kStandbyPartition};
}

// The DDS side of the plant: its topics, and the transport the tick server runs on.
class PlantService final : public PlantTransport {
 public:
  PlantService(const PlantServiceConfig& cfg, const BipedModel& model, InitialStates states)
      : cfg_(cfg),
        participant_(cfg.domain),
        t_sensor_(participant_, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream()),
        t_sensor_b_(participant_, &pivot_msg_SensorState_desc, lane_topic("SensorState", "b"), dds::qos::stream()),
        t_truth_(participant_, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream()),
        t_control_(participant_, &pivot_msg_SimControl_desc, "SimControl", dds::qos::command()),
        t_estop_(participant_, &pivot_msg_EStop_desc, "EStop", dds::qos::command()),
        w_sensor_(participant_, t_sensor_, dds::qos::stream()),
        w_sensor_b_(participant_, t_sensor_b_, dds::qos::stream()),
        w_truth_(participant_, t_truth_, dds::qos::stream()),
        r_control_(participant_, t_control_, dds::qos::command_reader()),
        r_estop_(participant_, t_estop_, dds::qos::command_reader()),
        status_(participant_, cfg.name, cfg.status_period_s),
        stage_(cfg, model, std::move(states), [this](const std::string& e) { status_.set_error(e); }),
        server_(cfg_, stage_, *this, dds::steady_seconds, cfg.delivery == InputDelivery::Listener),
        commands_(
            participant_, cfg.delivery, [this] { server_.on_commands(); }, own_lanes(cfg)) {}

  int run(double max_seconds) {
    // Listener delivery: commands are taken in Cyclone's receive thread as they arrive, stamped
    // with their reception time (take_command); the tick server answers or offers them there.
    if (cfg_.backup_tick.cpu >= 0 && cfg_.backup_tick.second_intake && !cfg_.lockstep)
      second_intake_ =
          std::make_unique<SecondIntake>(cfg_, splits_lanes(cfg_) ? std::vector<std::string>{dds::kStandbyPartition} : own_lanes(cfg_),
                                         [this](const std::string& e) { status_.set_error(e); });
    if (cfg_.backup_tick.cpu >= 0 && cfg_.backup_tick.lane_b_sensors != LaneBSensors::Tick && !cfg_.lockstep) start_lane_b_sensors();
    commands_.start();
    server_.run(max_seconds, dds::stop_requested);
    if (lane_b_sensors_) {
      log::info("lane b's sensor samples from core ", cfg_.backup_tick.cpu, ": ", lane_b_sensors_->delivered(), " of ",
                lane_b_sensors_->posted(), " handed over (", lane_b_sensors_->dropped(), " dropped from a full queue or at the stop; ",
                cfg_.backup_tick.lane_b_sensors == LaneBSensors::Paced ? "paced" : "woken", ", ", lane_b_sensors_->wakes(),
                " woken by the tick), written to SensorState_b when it had a reader; ", lane_b_write_errors_.load(), " writes failed");
      lane_b_sensors_.reset();
    }
    const auto lock = commands_.lock();
    status_.tick(pivot_msg_STATE_STOPPING, counters(), true);
    log::info("stopped after ", server_.summary());
    if (second_intake_)
      log::info("second intake: ", second_intake_->restarts(), " relay restarts, ", second_intake_->dropped(),
                " commands dropped (the ring full)");
    return 0;
  }

 private:
  std::unique_lock<std::mutex> lock_inputs() override { return commands_.lock(); }

  // The next JointCommand with who wrote it and its authenticated rank (the stage arbitrates).
  std::optional<JointCommandSample> take_command() override { return commands_.take(); }
  std::optional<JointCommandSample> take_second_intake() override { return second_intake_ ? second_intake_->take() : std::nullopt; }

  // Everything queued is taken each cycle; the stage carries out max_per_tick and refuses the
  // rest as a flood, so the queue (resource limits) never stays full.
  void take_controls() override {
    while (auto m = r_estop_.take()) {  // the e-stop first: it governs this very tick
      ++counters_.messages_in;
      stage_.estop(dds::from_msg(*m), dds::steady_seconds());
    }
    stage_.begin_cycle();
    while (auto m = r_control_.take()) {
      ++counters_.messages_in;
      if (stage_.control(dds::from_msg(*m), dds::steady_seconds())) server_.publish();
    }
  }

  dds::ServiceCounters counters() {
    const PlantStageCounters s = stage_.counters();
    dds::ServiceCounters c = counters_;
    c.messages_in += commands_.taken();
    c.messages_out = 2 * server_.samples_out();
    c.loops = s.steps;
    c.deadline_misses = server_.deadline_misses();
    c.rejected = s.rejected + dds::rejected_samples(r_control_.get()) + commands_.rejected();
    c.fallbacks = s.fallbacks;
    c.source_switches = s.source_switches;
    if (second_intake_) c.helper_restarts = static_cast<std::uint32_t>(second_intake_->restarts());
    return c;
  }

  void heartbeat() override {
    if (const auto n = commands_.writers_changed()) log::info(*n, " JointCommand writer(s)");
    counters_.input_writers = commands_.writers();
    if (second_intake_ && ++heartbeats_ % 20 == 0) second_intake_->check();
    status_.tick(stage_.degraded() ? pivot_msg_STATE_DEGRADED : pivot_msg_STATE_RUNNING, counters());
  }

  // Ground truth first: the sensor sample goes out last, as from hardware, and nothing of the
  // plant's own follows it on the chain's core. DDS writers are thread-safe: no lock needed.
  // Lane b's copy (SensorState_b, read by the standby lane's estimator) after lane a's, from the
  // backup's core when there is one (backup_tick.lane_b_sensors), so the tick is on its way
  // before lane b's copy costs anything on core 0; written only while it has a reader.
  void write(const PlantSample& s) override {
    w_truth_.write(dds::to_msg(s.truth));
    const pivot_msg_SensorState m = dds::to_msg(s.sensors, s.truth.seq, s.truth.stamp_ns);
    w_sensor_.write(m);
    if (lane_b_sensors_)
      lane_b_sensors_->post(m);
    else if (w_sensor_b_.matched() > 0)
      w_sensor_b_.write(m);
  }

  // Paced by the tick: the thread looks for each sample when it is due, so the tick never pays
  // for waking it (a system call and an interrupt to core 1, on core 0 before lane a's stages run).
  HandoffPacing lane_b_pacing() const {
    HandoffPacing p;
    if (cfg_.backup_tick.lane_b_sensors == LaneBSensors::Woken) return p;
    p.period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / cfg_.physics.physics_rate_hz));
    return p;
  }

  // The thread on the backup's core, just below the tick's own priority (a backup tick preempts
  // it; lane b's stages there do not).
  void start_lane_b_sensors() {
    CpuPlacement place;
    place.cpus = {cfg_.backup_tick.cpu};
    place.fifo_priority = cfg_.placement.fifo_priority > 1 ? cfg_.placement.fifo_priority - 1 : 0;
    lane_b_sensors_ = std::make_unique<SampleHandoff<pivot_msg_SensorState>>(
        [this](const pivot_msg_SensorState& m) {
          if (w_sensor_b_.matched() == 0) return;
          try {
            w_sensor_b_.write(m);
          } catch (const dds::DdsError& e) {
            if (lane_b_write_errors_++ % 1000 == 0)
              log::warn("SensorState_b ", m.seq, ": ", e.what(), " (", lane_b_write_errors_.load(), " so far)");
          }
        },
        place, "plant-lane-b", lane_b_pacing());
    for (const std::string& a : lane_b_sensors_->placement().applied) log::info("placement of lane b's sensor samples: ", a);
    for (const std::string& w : lane_b_sensors_->placement().skipped) log::warn("placement of lane b's sensor samples: ", w);
  }
  void deliver_inputs(std::chrono::milliseconds for_at_most) override { commands_.pump(for_at_most); }
  void wait_for_command(std::chrono::nanoseconds at_most) override { commands_.wait(at_most); }

  PlantServiceConfig cfg_;
  dds::Participant participant_;
  dds::Topic t_sensor_, t_sensor_b_, t_truth_, t_control_, t_estop_;
  dds::Writer<pivot_msg_SensorState> w_sensor_, w_sensor_b_;
  dds::Writer<pivot_msg_GroundTruth> w_truth_;
  dds::Reader<pivot_msg_SimControl> r_control_;
  dds::Reader<pivot_msg_EStop> r_estop_;
  dds::StatusPublisher status_;
  PlantStage stage_;
  PlantTickServer server_;
  dds::ServiceCounters counters_;
  std::unique_ptr<SecondIntake> second_intake_;
  std::uint64_t heartbeats_ = 0;
  std::unique_ptr<SampleHandoff<pivot_msg_SensorState>> lane_b_sensors_;  // before the writers go
  std::atomic<std::uint64_t> lane_b_write_errors_{0};
  dds::CommandIntake commands_;  // last: its listener goes first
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
                               {"--robot-scale", "factors on the plant's robot, e.g. torso_mass=1.1,femur_length=0.95"},
                               {"--contact", "pinned | frictional: the ODE plant's feet (plant.yaml physics.contact)"},
                               {"--terrain", "the ground: a terrain file (deploy/config/terrain/*.yaml) over plant.yaml's"},
                               {"--noise", "sensor noise: a noise file (deploy/config/noise/*.yaml) over plant.yaml's physics.noise"}}};
  return dds::service_main(argc, argv, spec, [](const dds::ServiceArgs& args) {
    PlantServiceConfig cfg = load_plant_service_config(args.config);
    apply_plant_options(cfg, {args.option("--clock"), args.option("--initial"), args.option("--engine"), args.option("--noise-seed"),
                              args.option("--robot"), args.option("--robot-scale"), args.option("--contact"), args.option("--terrain"),
                              args.option("--noise")});
    cfg.domain = dds::domain_from_env(args.domain.value_or(cfg.domain));
    log::service_name() = cfg.name;
    const BipedModel model(plant_robot_parameters(cfg));
    if (!cfg.robot_scale.empty()) log::info("model error: the plant simulates ", cfg.robot, " scaled by ", to_string(cfg.robot_scale));
    if (const SensorNoise& n = cfg.physics.noise; n.enabled())
      log::info("sensor noise: encoders ", n.encoder_resolution, " rad, ", n.encoder_velocity_std, " rad/s; gyro ", n.gyro_std, " + ",
                n.gyro_bias, " rad/s; accelerometer ", n.accel_std, " + ", n.accel_bias, " m/s^2; orientation ", n.orientation_std, " + ",
                n.orientation_bias, " rad; torque ", n.torque_std, " N m (seed ", n.seed, ")");
    InitialStates states = load_initial_states(cfg.initial_states, model);  // the stage refuses an unknown initial_state
    log::info("DDS config ", dds::ensure_loopback_config());
    if (clear_placement_in_lockstep(cfg)) log::info("placement: skipped in lockstep (cores, SCHED_FIFO and mlockall are for real time)");
    dds::place_service(cfg.placement);
    const auto idle_poll = dds::keep_cores_awake(cfg.placement);
    // With a second intake the plant's own receive threads stay on its core: a stall of the
    // backup's core (the relay's) then holds neither lane's answers.
    if (cfg.backup_tick.cpu >= 0 && cfg.backup_tick.second_intake && !cfg.lockstep && !cfg.placement.cpus.empty())
      cfg.placement.receive_cpus = cfg.placement.cpus;
    PlantService service(cfg, model, std::move(states));
    dds::place_receive_threads(cfg.placement);  // the participant's threads exist now
    return service.run(args.max_seconds);
  });
}
