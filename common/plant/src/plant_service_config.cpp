#include "pivot/plant/plant_service_config.hpp"

#include <sched.h>

#include <cstdlib>
#include <filesystem>

#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/plant/plant_config_loader.hpp"

namespace pivot {
namespace {

bool parse_clock(const std::string& s) {
  if (s == "realtime") return false;
  if (s == "lockstep") return true;
  throw ConfigError("clock must be 'realtime' or 'lockstep', got '" + s + "'");
}

// backup_tick.second_intake: lanes (each lane's answers through one intake) | all (both through
// both) | off; `r` reports a bad value. Returns whether there is a second intake.
bool set_second_intake(BackupTickConfig& t, const std::string& v, const YamlReader& r) {
  if (v == "lanes" || v == "true") return t.split_lanes = true, true;
  if (v == "all") return t.split_lanes = false, true;
  if (v == "off" || v == "false") return false;
  r.fail("second_intake", "must be lanes, all or off, not '" + v + "'");
  return false;
}

// backup_tick.lane_b_sensors: paced | woken | tick; `r` reports a bad value.
LaneBSensors parse_lane_b_sensors(const std::string& v, const YamlReader& r) {
  if (v == "paced") return LaneBSensors::Paced;
  if (v == "woken") return LaneBSensors::Woken;
  if (v == "tick") return LaneBSensors::Tick;
  r.fail("lane_b_sensors", "must be paced, woken or tick, not '" + v + "'");
  return LaneBSensors::Paced;
}
const char* lane_b_sensors_name(LaneBSensors l) { return l == LaneBSensors::Paced ? "paced" : l == LaneBSensors::Woken ? "woken" : "tick"; }

PlantEngine parse_engine(const std::string& s) {
  if (s == "ode") return PlantEngine::Ode;
  if (s == "model") return PlantEngine::Model;
  throw ConfigError("engine must be 'ode' or 'model', got '" + s + "'");
}

}  // namespace

PlantServiceConfig load_plant_service_config(const std::string& path) {
  const YamlReader r = YamlReader::from_file(path);
  r.only_keys({"service", "robot", "robot_scale", "initial_states", "initial_state", "clock", "engine", "command_timeout_s", "damping_gain",
               "max_damping_gain", "reject_factor", "lockstep_resend_s", "stance_grace_s", "impact_anticipation", "sim_control", "physics",
               "command_writers", "backup_tick", "terrain"});
  PlantServiceConfig c;
  const ServiceSection service = load_service_section(r, c.name);
  c.name = service.name;
  c.domain = service.domain;
  c.status_period_s = service.status_period_s;
  c.delivery = service.delivery;
  c.placement = service.placement;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  auto rel = [&](const std::string& p) { return std::filesystem::path(p).is_absolute() ? p : (dir / p).string(); };
  c.robot = rel(r.text("robot", c.robot));
  try {
    c.robot_scale = parse_robot_scales(r.text("robot_scale", ""));
  } catch (const std::invalid_argument& e) {
    r.fail("robot_scale", e.what());
  }
  c.initial_states = rel(r.text("initial_states", c.initial_states));
  c.initial_state = r.text("initial_state", c.initial_state);
  try {
    c.lockstep = parse_clock(r.text("clock", "realtime"));
    c.engine = parse_engine(r.text("engine", "ode"));
  } catch (const ConfigError& e) {
    throw ConfigError(r.origin() + ": " + e.what());
  }
  ArbiterConfig& a = c.arbiter;
  a.command_timeout_s = r.number("command_timeout_s", a.command_timeout_s);
  a.damping_gain = r.number("damping_gain", a.damping_gain);
  a.max_damping_gain = r.number("max_damping_gain", a.max_damping_gain);
  a.reject_factor = r.number("reject_factor", a.reject_factor);
  c.lockstep_resend_s = r.number("lockstep_resend_s", c.lockstep_resend_s);
  c.stance_grace_s = r.number("stance_grace_s", c.stance_grace_s);
  if (!(c.stance_grace_s >= 0 && c.stance_grace_s < 1.0 / c.physics.physics_rate_hz))
    r.fail("stance_grace_s", "must be >= 0 and below one tick period");
  if (r.has("impact_anticipation")) {
    const YamlReader w = r.child("impact_anticipation");
    w.only_keys({"samples", "ticks"});
    const long samples = w.integer("samples", a.anticipation_samples), ticks = w.integer("ticks", a.anticipation_ticks);
    if (samples < 0 || samples > 20) w.fail("samples", "must be 0 .. 20");
    if (ticks < 0 || ticks > 20) w.fail("ticks", "must be 0 .. 20");
    a.anticipation_samples = static_cast<int>(samples);
    a.anticipation_ticks = static_cast<int>(ticks);
  }
  if (a.command_timeout_s <= 0) r.fail("command_timeout_s", "must be > 0");
  if (a.damping_gain < 0) r.fail("damping_gain", "must be >= 0");
  if (a.max_damping_gain < a.damping_gain) r.fail("max_damping_gain", "must be >= damping_gain");
  if (a.reject_factor < 1) r.fail("reject_factor", "must be >= 1");
  if (c.lockstep_resend_s <= 0) r.fail("lockstep_resend_s", "must be > 0");
  if (r.has("sim_control")) {
    const YamlReader s = r.child("sim_control");
    s.only_keys({"max_per_tick", "max_push_duration_s", "max_push_force_n", "max_push_impulse_ns"});
    c.control.max_per_tick = static_cast<int>(s.integer("max_per_tick", c.control.max_per_tick));
    c.control.max_push_duration_s = s.number("max_push_duration_s", c.control.max_push_duration_s);
    c.control.max_push_force_n = s.number("max_push_force_n", c.control.max_push_force_n);
    c.control.max_push_impulse_ns = s.number("max_push_impulse_ns", c.control.max_push_impulse_ns);
    if (!(c.control.max_push_impulse_ns > 0)) s.fail("max_push_impulse_ns", "must be > 0");
    if (c.control.max_per_tick < 1) s.fail("max_per_tick", "must be >= 1");
  }
  if (r.has("command_writers")) {
    const YamlReader w = r.child("command_writers");
    w.only_keys({"late_samples", "rejoin_samples", "return_samples"});
    ArbitrationConfig& o = a.ownership;
    const auto back = w.integer("return_samples", static_cast<long>(o.return_samples));
    if (back < 0 || back > 100000) w.fail("return_samples", "must be 0 .. 100000");
    o.return_samples = static_cast<std::uint64_t>(back);
    const auto late = w.integer("late_samples", static_cast<long>(o.late_samples));
    const auto rejoin = w.integer("rejoin_samples", static_cast<long>(o.rejoin_samples));
    if (late < 0 || late > 1000) w.fail("late_samples", "must be 0 .. 1000");
    if (rejoin < 1 || rejoin > 100000) w.fail("rejoin_samples", "must be 1 .. 100000");
    o.late_samples = static_cast<std::uint64_t>(late);
    o.rejoin_samples = static_cast<std::uint64_t>(rejoin);
    w.validated(o);
  }
  if (r.has("physics")) c.physics = load_plant_config(r.child("physics"));
  if (const std::string terrain = plant_terrain_path(r, path); !terrain.empty()) set_terrain_file(c.physics, terrain);
  if (r.has("backup_tick")) {
    const YamlReader b = r.child("backup_tick");
    b.only_keys({"cpu", "grace_s", "second_intake", "second_intake_records", "lane_b_sensors"});
    BackupTickConfig& t = c.backup_tick;
    t.cpu = static_cast<int>(b.integer("cpu", t.cpu));
    t.grace_s = b.number("grace_s", t.grace_s);
    t.second_intake = set_second_intake(t, b.text("second_intake", t.second_intake ? (t.split_lanes ? "lanes" : "all") : "off"), b);
    const auto records = b.integer("second_intake_records", static_cast<long>(t.second_intake_records));
    if (records < 16 || records > 65536) b.fail("second_intake_records", "must be in 16..65536");
    t.second_intake_records = static_cast<std::uint64_t>(records);
    t.lane_b_sensors = parse_lane_b_sensors(b.text("lane_b_sensors", lane_b_sensors_name(t.lane_b_sensors)), b);
    if (t.cpu < -1 || t.cpu >= CPU_SETSIZE) b.fail("cpu", "must be a core number, or -1 for none");
    if (!(t.grace_s > 0 && t.grace_s < 1.0 / c.physics.physics_rate_hz)) b.fail("grace_s", "must be > 0 and below one tick period");
  }
  // Overrides for comparing runs (pivot bench --levers): $PIVOT_BACKUP_TICK=off|CPU; no backup
  // with $PIVOT_PLACEMENT=off (it is a placement: a pinned thread at SCHED_FIFO).
  if (const char* e = std::getenv("PIVOT_BACKUP_TICK"); e && *e) {
    const std::string v = e;
    if (v == "off") {
      c.backup_tick.cpu = -1;
    } else {
      const YamlReader b = YamlReader::from_string("cpu: " + v, "$PIVOT_BACKUP_TICK");
      c.backup_tick.cpu = static_cast<int>(b.integer("cpu", -1));
      if (c.backup_tick.cpu < 0 || c.backup_tick.cpu >= CPU_SETSIZE) b.fail("cpu", "must be 'off' or a core number");
    }
  }
  if (const char* p = std::getenv("PIVOT_PLACEMENT"); p && std::string(p) == "off") c.backup_tick.cpu = -1;
  // $PIVOT_SECOND_INTAKE=off: the backup without a second intake (pivot bench --levers)
  if (const char* e = std::getenv("PIVOT_SECOND_INTAKE"); e && *e)
    c.backup_tick.second_intake =
        set_second_intake(c.backup_tick, e, YamlReader::from_string(std::string("second_intake: ") + e, "$PIVOT_SECOND_INTAKE"));
  if (const char* e = std::getenv("PIVOT_LANE_B_SENSORS"); e && *e)
    c.backup_tick.lane_b_sensors =
        parse_lane_b_sensors(e, YamlReader::from_string(std::string("lane_b_sensors: ") + e, "$PIVOT_LANE_B_SENSORS"));
  a.tick_s = 1.0 / c.physics.physics_rate_hz;
  a.torque_limit = load_robot_parameters(c.robot).torque_limit;
  return c;
}

void apply_plant_robot_options(PlantServiceConfig& c, const std::optional<std::string>& robot,
                               const std::optional<std::string>& robot_scale) {
  if (robot) {
    c.robot = resolve_config(*robot);
    c.arbiter.torque_limit = load_robot_parameters(c.robot).torque_limit;
  }
  if (robot_scale) {
    try {
      for (const RobotScale& s : parse_robot_scales(*robot_scale)) c.robot_scale.push_back(s);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("--robot-scale: ") + e.what());
    }
  }
}

RobotParameters plant_robot_parameters(const PlantServiceConfig& c) {
  try {
    return scaled(load_robot_parameters(c.robot), c.robot_scale);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.robot + " scaled by " + to_string(c.robot_scale) + ": " + e.what());
  }
}

void apply_plant_service_options(PlantServiceConfig& c, const std::optional<std::string>& clock, const std::optional<std::string>& initial,
                                 const std::optional<std::string>& engine, const std::optional<std::string>& noise_seed) {
  if (clock) c.lockstep = parse_clock(*clock);
  if (initial) c.initial_state = *initial;
  if (engine) c.engine = parse_engine(*engine);
  if (noise_seed) {
    try {
      std::size_t used = 0;
      c.physics.noise.seed = std::stoull(*noise_seed, &used);
      if (used != noise_seed->size()) throw std::invalid_argument("trailing characters");
    } catch (const std::logic_error&) {
      throw ConfigError("--noise-seed must be a non-negative integer, got '" + *noise_seed + "'");
    }
  }
}

void apply_plant_options(PlantServiceConfig& c, const PlantOptions& o) {
  apply_plant_service_options(c, o.clock, o.initial, o.engine, o.noise_seed);
  apply_plant_robot_options(c, o.robot, o.robot_scale);
  if (o.contact) {
    if (*o.contact == "pinned")
      c.physics.contact = ContactModel::Pinned;
    else if (*o.contact == "frictional")
      c.physics.contact = ContactModel::Frictional;
    else
      throw ConfigError("--contact must be pinned or frictional, got '" + *o.contact + "'");
  }
  if (o.noise) set_noise_file(c.physics, resolve_config(*o.noise));
  if (o.terrain) {
    set_terrain_file(c.physics, resolve_config(*o.terrain));
  } else {
    try {
      c.physics.validate();  // --contact pinned on plant.yaml's terrain
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("--contact: ") + e.what());
    }
  }
}

bool clear_placement_in_lockstep(PlantServiceConfig& c) {
  if (!c.lockstep) return false;
  CpuPlacement& p = c.placement;
  const bool set = !p.cpus.empty() || p.fifo_priority > 0 || p.receive_fifo_priority > 0 || p.lock_memory || c.backup_tick.cpu >= 0;
  p.cpus.clear();
  p.fifo_priority = 0;
  p.receive_fifo_priority = 0;
  p.lock_memory = false;
  c.backup_tick.cpu = -1;
  return set;
}

}  // namespace pivot
