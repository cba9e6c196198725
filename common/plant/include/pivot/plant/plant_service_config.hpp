#pragma once
// The plant service's configuration file (deploy/config/plant.yaml) and its command-line
// overrides: the arbiter's limits, the SimControl limits, the physics, the clock.
#include <optional>
#include <string>

#include "pivot/config/service_section.hpp"
#include "pivot/plant/plant_config.hpp"
#include "pivot/plant/command_arbiter.hpp"
#include "pivot/plant/sim_control.hpp"
#include "pivot/model/robot_scaling.hpp"
#include <vector>

namespace pivot {

enum class LaneBSensors { Paced, Woken, Tick };

// Real time: a second thread on another core that serves a tick the primary core has not
// started within the grace (pivot/plant/backed_up_tick_schedule.hpp).
struct BackupTickConfig {
  int cpu = -1;           // the backup's core; -1: no backup
  double grace_s = 9e-4;  // how long after the due time the backup takes the tick (at the plant's SCHED_FIFO)
  // A second intake on the backup's core (pivot_command_relay, pivot/plant/command_ring.hpp): the
  // commands also come in through receive threads there, so a tick the backup serves while the
  // plant's own receive threads are stalled with core 0 still has the other lane's answers.
  bool second_intake = true;
  // With the second intake, each lane's answers through one intake: the plant's own receive
  // threads take the primary lane's partition only, the relay the standby's (their cores are the
  // lanes' cores, so a core's stall holds only the lane that stalled with it, and neither lane's
  // traffic costs the other's intake). false: both intakes take both lanes (second_intake: all).
  bool split_lanes = true;
  std::uint64_t second_intake_records = 1024;  // the ring's capacity
  double relay_restart_s = 1.0;                // a relay that ended is started again after this
  double relay_hung_s = 0.25;                  // a relay whose heartbeat is older than this is hung: killed
  // Lane b's sensor samples (SensorState_b; backup_tick.lane_b_sensors): paced, written by a
  // thread on the backup's core that looks for each sample when it is due (the tick, above lane
  // a's stages on core 0, sends lane a's sample and goes on, paying for no wake-up); woken, the
  // same thread woken by the tick for each sample; tick, the tick writes both. Without a backup,
  // or in lockstep, the tick writes both.
  LaneBSensors lane_b_sensors = LaneBSensors::Paced;
};

struct PlantServiceConfig {
  std::string name = "plant";
  int domain = 0;
  double status_period_s = 0.5;
  InputDelivery delivery = InputDelivery::Listener;  // of JointCommand in lockstep (realtime takes it at the tick)
  CpuPlacement placement;
  BackupTickConfig backup_tick;         // backup_tick: cpu, grace_s ($PIVOT_BACKUP_TICK=off|CPU; off with $PIVOT_PLACEMENT=off)
  std::string robot = "robot.yaml";     // resolved against the file's folder
  std::vector<RobotScale> robot_scale;  // model error: factors on the plant's robot only
  std::string initial_states = "initial_states.yaml";
  std::string initial_state = "walking";
  bool lockstep = false;
  PlantEngine engine = PlantEngine::Ode;
  double lockstep_resend_s = 0.05;
  double stance_grace_s = 0.0009;  // real time: the first tick of a new stance waits this long for its answer before damping
  ArbiterConfig arbiter;           // command_timeout_s, damping_gain, max_damping_gain, reject_factor
  SimControlConfig control;        // sim_control: max_per_tick, max_push_duration_s, max_push_force_n
  PlantConfig physics;
};

PlantServiceConfig load_plant_service_config(const std::string& path);
// --clock, --initial, --engine, --noise-seed; throws ConfigError on a bad value.
void apply_plant_service_options(PlantServiceConfig& c, const std::optional<std::string>& clock, const std::optional<std::string>& initial,
                                 const std::optional<std::string>& engine, const std::optional<std::string>& noise_seed);
// --robot FILE (relative to the working directory or the config folder) and --robot-scale LIST
// (appended to plant.yaml's robot_scale); throws ConfigError on a bad value.
void apply_plant_robot_options(PlantServiceConfig& c, const std::optional<std::string>& robot,
                               const std::optional<std::string>& robot_scale);
// The plant service's command-line options, each unset when not given.
struct PlantOptions {
  std::optional<std::string> clock, initial, engine, noise_seed, robot, robot_scale;
  std::optional<std::string> contact;  // pinned | frictional: physics.contact (the ODE plant's)
  std::optional<std::string> terrain;  // a terrain file over plant.yaml's `terrain:`
  std::optional<std::string> noise;    // a sensor noise file over physics.noise (deploy/config/noise/)
};
// All of them: apply_plant_service_options, then apply_plant_robot_options.
void apply_plant_options(PlantServiceConfig& c, const PlantOptions& o);
// Lockstep runs flat out: at SCHED_FIFO, pinned, it would starve every other process on its
// cores. In lockstep the placement (cores, SCHED_FIFO, receive-thread priority, mlockall) and
// the backup tick are cleared; true if anything was set. Real time: unchanged, false.
bool clear_placement_in_lockstep(PlantServiceConfig& c);
// The robot the plant simulates: c.robot with c.robot_scale applied.
RobotParameters plant_robot_parameters(const PlantServiceConfig& c);

}  // namespace pivot
