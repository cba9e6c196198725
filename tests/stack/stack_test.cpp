// The distributed stack in lockstep: plant, estimator, planner and MPC as separate processes
// over DDS walk 100 steps within the walking criteria, and the trajectory is the one-process
// wiring's (estimator included) to numerical noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "GroundTruth.h"
#include "JointCommand.h"
#include "RobotState.h"
#include "SensorState.h"
#include "pivot/dds/dds.hpp"
#include "pivot/plant/ode_plant.hpp"
#include "pivot/sim/walking_simulation.hpp"
#include "process.hpp"
#include "test_support.hpp"

using namespace pivot;
using namespace std::chrono_literals;
using pivot::test::robot;

namespace {

std::string log_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "pivot_tests";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

using Env = std::vector<std::pair<std::string, std::string>>;

// A service's DDS Security identity in `keystore` ("" : unsecured).
Env identity(const std::string& keystore, const std::string& name) {
  if (keystore.empty()) return {{"PIVOT_IDENTITY", ""}};
  return {{"PIVOT_KEYS", keystore}, {"PIVOT_IDENTITY", name}};
}

// The three controller services on a domain, with per-test log files.
struct ControllerServices {
  // `controller`: a controller by name for the planner and the MPC ($PIVOT_CONTROLLER); empty: their config's.
  ControllerServices(const std::string& domain, const std::string& tag, const std::string& estimator_config = "",
                     const std::string& keystore = "", const std::string& controller = "")
      : estimator(estimator_config.empty()
                      ? std::vector<std::string>{PIVOT_BIN_DIR "/pivot_estimator", "--domain", domain}
                      : std::vector<std::string>{PIVOT_BIN_DIR "/pivot_estimator", "--domain", domain, "--config", estimator_config},
                  log_path(tag + "_estimator.log"), identity(keystore, "estimator")),
        planner({PIVOT_BIN_DIR "/pivot_planner", "--domain", domain}, log_path(tag + "_planner.log"),
                with_controller(identity(keystore, "planner"), controller)),
        mpc({PIVOT_BIN_DIR "/pivot_mpc", "--domain", domain}, log_path(tag + "_mpc.log"),
            with_controller(identity(keystore, "mpc"), controller)) {
    std::this_thread::sleep_for(500ms);  // let them discover each other before the plant starts
  }
  static Env with_controller(Env env, const std::string& controller) {
    if (!controller.empty()) env.emplace_back("PIVOT_CONTROLLER", controller);
    return env;
  }
  // Stops them, expecting clean exits.
  void stop() {
    EXPECT_EQ(mpc.stop(), 0);
    EXPECT_EQ(planner.stop(), 0);
    EXPECT_EQ(estimator.stop(), 0);
  }
  test::ChildProcess estimator, planner, mpc;
};

struct PostImpact {
  double t;
  Eigen::Vector4d s;  // x_c, y_c, L_x/m, L_y/m
};

Eigen::Vector4d post_state(const CanonicalState& c) {
  const Eigen::Vector3d r = robot().com<double>(c.q);
  const Eigen::Vector3d L = robot().angular_momentum<double>(c.q, c.qd) / robot().total_mass();
  return {r.x(), r.y(), L.x(), L.y()};
}

}  // namespace

// The controller stages as components of one process (pivot_chain), each with its own participant.
struct ComposedControllers {
  ComposedControllers(const std::string& domain, const std::string& tag)
      : chain({PIVOT_BIN_DIR "/pivot_chain", "--domain", domain}, log_path(tag + "_chain.log"), identity("", "")) {
    std::this_thread::sleep_for(500ms);
  }
  void stop() { EXPECT_EQ(chain.stop(), 0) << chain.log(); }
  test::ChildProcess chain;
};

// The stack in lockstep on `domain` for kSteps steps, compared with the one-process wiring
// from the same initial state; secured with the identities of `keystore` unless ""; the
// controller stages as separate processes, or `composed` in one.
void lockstep_walk_like_one_process(int domain, const std::string& tag, const std::string& keystore, bool composed = false) {
  constexpr unsigned kSteps = 100;
  const std::string d = std::to_string(domain);
  if (!keystore.empty()) {  // this process reads GroundTruth as the monitor does
    setenv("PIVOT_KEYS", keystore.c_str(), 1);
    setenv("PIVOT_IDENTITY", "monitor", 1);
  }
  dds::Participant p(domain);
  unsetenv("PIVOT_IDENTITY");
  ASSERT_EQ(p.identity(), keystore.empty() ? "" : "monitor");
  dds::Topic t(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, t, dds::qos::stream_history(4096));
  std::optional<ControllerServices> separate;
  std::optional<ComposedControllers> chain;
  ASSERT_TRUE(!composed || keystore.empty()) << "pivot_chain runs unsecured";
  if (composed)
    chain.emplace(d, tag);
  else
    separate.emplace(d, tag, "", keystore);
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "lockstep", "--initial", "walking"},
                           log_path(tag + "_plant.log"), identity(keystore, "plant"));
  std::vector<PostImpact> dist;
  double max_u = 0, min_fn = 1e9, max_ratio = 0, max_impact_ratio = 0;
  std::uint64_t last_seq = 0, gaps = 0;
  unsigned step = 0;
  bool fallen = false;
  const auto deadline = std::chrono::steady_clock::now() + 400s;
  while (step < kSteps && !fallen && std::chrono::steady_clock::now() < deadline) {
    truth.wait(100ms);
    while (auto g = truth.take()) {
      if (last_seq && g->seq == last_seq) continue;  // lockstep re-publication of an unanswered sample
      if (last_seq && g->seq != last_seq + 1) ++gaps;
      last_seq = g->seq;
      fallen = fallen || g->fallen;
      for (double u : g->applied_torque) max_u = std::max(max_u, std::abs(u));
      // The sample that ends at an impact carries the impact impulse over the tick, not a contact
      // force (RunStatistics leaves it out the same way); its ratio is reported apart.
      const bool impact_sample = g->step_index > step;
      if (g->seq > 1 && !impact_sample) {
        min_fn = std::min(min_fn, g->pivot_force.z);
        if (g->pivot_force.z > 0) max_ratio = std::max(max_ratio, std::hypot(g->pivot_force.x, g->pivot_force.y) / g->pivot_force.z);
      }
      if (impact_sample && g->pivot_force.z > 0)
        max_impact_ratio = std::max(max_impact_ratio, std::hypot(g->pivot_force.x, g->pivot_force.y) / g->pivot_force.z);
      if (g->step_index > step) {
        step = g->step_index;
        CanonicalState c;
        for (int i = 0; i < kNumQ; ++i) {
          c.q(i) = g->q[i];
          c.qd(i) = g->qd[i];
        }
        dist.push_back({g->sim_time, post_state(c)});
      }
    }
  }
  ASSERT_FALSE(fallen) << plant.log();
  ASSERT_EQ(step, kSteps) << "the stack did not walk " << kSteps << " steps in time; plant log:\n" << plant.log();
  EXPECT_EQ(gaps, 0u) << "GroundTruth samples were lost (the comparison below needs all)";
  EXPECT_LE(max_u, 250 + 1e-9);
  EXPECT_GT(min_fn, 0);
  EXPECT_LE(max_ratio, 0.7 * (1 + kCoulombTolerance));  // a sliding foot is on the cone (docs/robot.md)
  EXPECT_EQ(plant.stop(), 0);
  if (chain)
    chain->stop();
  else
    separate->stop();
  // The one-process wiring with the estimator, from the same initial state.
  const PlantConfig pc = load_plant_config(YamlReader::from_file(resolve_config("plant.yaml")).child("physics"));
  WalkingSimulation sim(robot(), pc, load_controller_config(resolve_config("controller.yaml")));
  sim.use_estimator(EstimatorConfig{});
  sim.reset(Leg::Right, load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking").state);
  std::vector<PostImpact> one;
  while (sim.plant().step_index() < kSteps && !sim.plant().fallen())
    if (sim.tick().impact) one.push_back({sim.plant().time(), post_state(sim.plant().state())});
  ASSERT_EQ(one.size(), dist.size());
  double worst = 0, worst_t = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    worst = std::max(worst, (one[k].s - dist[k].s).cwiseAbs().maxCoeff());
    worst_t = std::max(worst_t, std::abs(one[k].t - dist[k].t));
  }
  // GroundTruth carries doubles exactly; the services compute what the one process computes.
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_t, 1e-6);
  std::printf(
      "[ measured ] lockstep stack%s%s, %u steps: max|u| %.1f, min F_n %.1f N, max ratio %.3f (the impact impulses' %.2f); "
      "vs one process: post-impact %.2e, impact times %.2e s\n",
      composed ? " (composed: pivot_chain)" : "", keystore.empty() ? "" : " (DDS Security)", step, max_u, min_fn, max_ratio,
      max_impact_ratio, worst, worst_t);
}

TEST(Stack, LockstepWalksHundredStepsLikeTheOneProcessWiring) { lockstep_walk_like_one_process(140, "stack", ""); }

// Every participant authenticated, every topic encrypted, each service with its own
// permissions from deploy/launch/topics.yaml: the same trajectory as without security.
TEST(Stack, SecureLockstepWalksLikeTheOneProcessWiring) {
  const std::string keys = (std::filesystem::temp_directory_path() / "pivot_stack_keys").string();
  ASSERT_EQ(std::system(("/usr/bin/python3 " PIVOT_DEPLOY_DIR "/tools/pivot_keys.py init --force --dir " + keys + " >/dev/null").c_str()),
            0);
  lockstep_walk_like_one_process(192, "stack_secure", keys);
}

// pivot_chain: estimator, planner and MPC as components of one process compute what the
// separate processes and the one-process wiring compute.
TEST(Stack, ComposedLockstepWalksLikeTheOneProcessWiring) { lockstep_walk_like_one_process(158, "stack_composed", "", true); }

// ... but not under DDS Security: Cyclone checks topic creation against the first participant
// of a process's domain, so the components' own grants would not hold; pivot_chain refuses.
TEST(Stack, RealtimeWalksTwentySeconds) {
  // 1 kHz on the wall clock; the plant damps if commands go stale. Rates and the
  // sensor -> command latency are printed (not asserted: the machine is shared).
  constexpr int kDomain = 141;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  dds::Topic t(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Topic ts(p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
  dds::Topic tc(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, t, dds::qos::stream_history(4096));
  dds::Reader<pivot_msg_SensorState> sensors(p, ts, dds::qos::stream_history(4096));
  dds::Reader<pivot_msg_JointCommand> commands(p, tc, dds::qos::command_stream_reader(4096));
  dds::WaitSet ws(p);
  ws.attach(truth);
  ws.attach(sensors);
  ws.attach(commands);
  ControllerServices controllers(d, "rt");
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "realtime", "--initial", "walking"},
                           log_path("rt_plant.log"));
  std::map<std::uint64_t, std::chrono::steady_clock::time_point> seen;
  std::vector<double> latency_us;
  std::uint64_t commands_seen = 0;
  double sim_time = 0;
  unsigned steps = 0;
  bool fallen = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 25s && sim_time < 20 && !fallen) {
    ws.wait(50ms);
    while (auto s = sensors.take()) seen[s->seq] = std::chrono::steady_clock::now();
    while (auto c = commands.take()) {
      ++commands_seen;
      const auto it = seen.find(c->sensor_seq);
      if (it != seen.end())
        latency_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - it->second).count());
    }
    while (auto g = truth.take()) {
      sim_time = g->sim_time;
      steps = g->step_index;
      fallen = fallen || g->fallen;
    }
    while (seen.size() > 5000) seen.erase(seen.begin());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(fallen) << plant.log();
  EXPECT_GE(sim_time, 20.0) << "20 s of walking in real time";
  EXPECT_GT(steps, 35u);
  std::sort(latency_us.begin(), latency_us.end());
  const auto pct = [&](double q) { return latency_us.empty() ? 0.0 : latency_us[static_cast<std::size_t>(q * (latency_us.size() - 1))]; };
  std::printf(
      "[ measured ] realtime stack: %.1f s simulated in %.1f s, %u steps, command rate %.0f Hz, "
      "sensor->command latency p50 %.0f us p99 %.0f us max %.0f us\n",
      sim_time, wall, steps, commands_seen / wall, pct(0.5), pct(0.99), pct(1.0));
  EXPECT_EQ(plant.stop(), 0);
  controllers.stop();
  EXPECT_NE(plant.log().find("impact: step 30"), std::string::npos);
}

// A lane late at every impact: the MPC leaves the first 2 samples of each step unanswered
// (fault injection), in real time and without a standby. The plant drives those ticks with the
// impact answer the MPC anticipated in its last command before the impact
// (pivot/controller/impact_anticipation.hpp, [PA eq. 4]) and never damps. The control: with the
// anticipation off, the same lane makes the plant damp at every impact.
struct LateLaneWalk {
  unsigned steps = 0;
  std::uint64_t damping_ticks = 0;
  bool fallen = false;
  std::string plant_log;
};

LateLaneWalk walk_with_a_lane_late_at_impacts(int domain, const std::string& tag, double seconds, bool anticipation) {
  const std::string d = std::to_string(domain);
  const std::string mpc_config = log_path(tag + "_mpc.yaml");
  {
    std::ifstream in(PIVOT_DEPLOY_DIR "/config/mpc.yaml");
    std::ofstream out(mpc_config);
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("impact_anticipation_s:", 0) != 0) out << line << "\n";
    out << "impact_anticipation_s: " << (anticipation ? "0.005" : "0") << "\n";
  }
  dds::Participant p(domain);
  dds::Topic t(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, t, dds::qos::stream_history(4096));
  const std::vector<std::pair<std::string, std::string>> fault = {{"PIVOT_FAULT_INJECTION", "1"}, {"PIVOT_FAULT_STEP_START_SILENCE", "2"}};
  test::ChildProcess estimator({PIVOT_BIN_DIR "/pivot_estimator", "--domain", d}, log_path(tag + "_estimator.log"));
  test::ChildProcess planner({PIVOT_BIN_DIR "/pivot_planner", "--domain", d}, log_path(tag + "_planner.log"));
  test::ChildProcess mpc({PIVOT_BIN_DIR "/pivot_mpc", "--domain", d, "--config", mpc_config}, log_path(tag + "_mpc.log"), fault);
  std::this_thread::sleep_for(500ms);
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "realtime", "--initial", "walking"},
                           log_path(tag + "_plant.log"));
  LateLaneWalk w;
  double sim_time = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds + 8) && sim_time < seconds && !w.fallen) {
    std::this_thread::sleep_for(20ms);
    while (auto g = truth.take()) {
      sim_time = g->sim_time;
      w.steps = g->step_index;
      w.damping_ticks = g->damping_ticks;
      w.fallen = w.fallen || g->fallen;
    }
  }
  EXPECT_EQ(plant.stop(), 0);
  EXPECT_EQ(mpc.stop(), 0);
  EXPECT_EQ(planner.stop(), 0);
  EXPECT_EQ(estimator.stop(), 0);
  EXPECT_NE(mpc.log().find("the first 2 samples of every step go unanswered"), std::string::npos) << mpc.log();
  w.plant_log = plant.log();
  return w;
}

// The plant's damping entries in its log: at an impact (the newest command for the previous
// stance) and by the watchdog. A watchdog damping is the machine's, not the late lane's, when its
// answers had all been held in transit (the sender's stamp to the plant's reception, from the
// plant's report of each damping) for the whole 20 ms timeout: the lane had answered in time and
// the machine held the answers; or when no impact falls within 25 ms of the stale window (from
// the owner's last answer to the damping): the lane is late only at impacts, so a lane that went
// silent mid-step was stalled by the machine. One lane cannot cover either; the standby tests
// judge them with a second lane.
struct DampingEntries {
  unsigned at_impact = 0, watchdog = 0, held_in_transit = 0, mid_step = 0;
};
DampingEntries damping_entries(const std::string& log) {
  DampingEntries e;
  std::vector<double> impact_ms;  // "impact: step N at t = X s", as sample numbers (1 kHz)
  struct Stale {
    long answered, damped;  // the owner's last answer, the damping's sample
    bool held = false;      // its answers held in transit for the whole timeout
  };
  std::vector<Stale> stale;
  std::istringstream in(log);
  bool open_watchdog = false;
  for (std::string line; std::getline(in, line);) {
    if (const std::size_t at = line.find("impact: step "); at != std::string::npos) {
      const std::size_t t = line.find(" at t = ", at);
      if (t != std::string::npos) impact_ms.push_back(1e3 * std::stod(line.substr(t + 8)));
    }
    if (line.find("the newest command is for the previous stance: damping") != std::string::npos) ++e.at_impact, open_watchdog = false;
    if (const std::size_t at = line.find("commands stale for more than"); at != std::string::npos) {
      ++e.watchdog, open_watchdog = true;
      const std::size_t s = line.find("damping at sample ", at), a = line.find("' answered ", at);
      const long damped = s == std::string::npos ? -1 : std::stol(line.substr(s + 18));
      const long answered = a == std::string::npos ? damped : std::stol(line.substr(a + 11));
      stale.push_back({answered, damped});
    }
    const std::size_t at = line.find("in transit (their sender's stamp to the plant) up to: ");
    if (open_watchdog && at != std::string::npos) {
      open_watchdog = false;
      const std::size_t ms = line.find("' ", at);
      if (ms != std::string::npos && std::stod(line.substr(ms + 2)) >= 20.0) ++e.held_in_transit, stale.back().held = true;
    }
  }
  for (const Stale& w : stale) {
    const bool near_impact = w.damped < 0 || std::any_of(impact_ms.begin(), impact_ms.end(), [&](double i) {
                               return i >= static_cast<double>(w.answered) - 25 && i <= static_cast<double>(w.damped) + 25;
                             });
    if (!w.held && !near_impact) ++e.mid_step;
  }
  return e;
}

TEST(Stack, ALaneLateAtEveryImpactIsCoveredByItsAnticipatedAnswer) {
  const LateLaneWalk w = walk_with_a_lane_late_at_impacts(143, "late_lane", 8.0, true);
  EXPECT_FALSE(w.fallen) << w.plant_log;
  EXPECT_GE(w.steps, 14u);
  // No damping at an impact (what the anticipation is for), and none by the watchdog unless the
  // machine held the lane's answers in transit for the whole timeout (CI, 2026-12-24: answers
  // computed in time reached the plant 30.8 ms after their stamps, mid-step: 11 damping ticks).
  const DampingEntries e = damping_entries(w.plant_log);
  EXPECT_EQ(e.at_impact, 0u) << w.plant_log;
  EXPECT_EQ(e.watchdog, e.held_in_transit + e.mid_step)
      << "a watchdog damping at an impact with the answers not held in transit: " << w.plant_log;
  if (e.watchdog == 0) {
    EXPECT_EQ(w.damping_ticks, 0u) << w.plant_log;
  }
  if (e.watchdog > 0)
    std::printf(
        "[ measured ] %u watchdog damping(s), %llu ticks: %u with the lane's answers held in transit >= 20 ms, %u with the lane "
        "silent mid-step, 25 ms or more from any impact (the machine)\n",
        e.watchdog, static_cast<unsigned long long>(w.damping_ticks), e.held_in_transit, e.mid_step);
  const std::string key = " driven by an anticipated impact answer (";
  const std::size_t at = w.plant_log.find(key);
  ASSERT_NE(at, std::string::npos) << w.plant_log;
  const unsigned impacts = static_cast<unsigned>(std::stoul(w.plant_log.substr(at + key.size())));
  EXPECT_GE(impacts + 1, w.steps) << "every impact but the last covered";
  std::printf("[ measured ] lane silent for 2 samples at each impact: %u steps, %u impacts anticipated, %llu damping ticks; %s\n", w.steps,
              impacts, static_cast<unsigned long long>(w.damping_ticks),
              w.plant_log.substr(w.plant_log.find("anticipation error max"), 40).c_str());

  const LateLaneWalk control = walk_with_a_lane_late_at_impacts(144, "late_lane_control", 4.0, false);
  EXPECT_GE(control.damping_ticks, control.steps) << "without the anticipation each impact damps: " << control.plant_log;
  std::printf("[ measured ] the control, anticipation off: %u steps, %llu damping ticks\n", control.steps,
              static_cast<unsigned long long>(control.damping_ticks));
}

// The stack over DDS on frictional ground (plant.yaml's default, physics.contact: frictional): 200 steps in
// lockstep, the estimator switching stance from the feet's contact, GroundTruth carrying both
// feet.
TEST(Stack, FrictionalLockstepWalksTwoHundredSteps) {
  constexpr int kDomain = 145;
  constexpr unsigned kSteps = 200;
  const std::string d = std::to_string(kDomain);
  const std::string plant_config = log_path("frictional_plant.yaml");
  {
    std::ifstream in(PIVOT_DEPLOY_DIR "/config/plant.yaml");
    std::ofstream out(plant_config);
    std::string line;
    bool frictional = false;
    while (std::getline(in, line)) {
      if (line.rfind("  contact: frictional", 0) == 0) frictional = true;
      if (line.rfind("robot:", 0) == 0) line = "robot: " PIVOT_DEPLOY_DIR "/config/robot.yaml";
      if (line.rfind("initial_states:", 0) == 0) line = "initial_states: " PIVOT_DEPLOY_DIR "/config/initial_states.yaml";
      if (line.rfind("terrain:", 0) == 0) line = "terrain: " PIVOT_DEPLOY_DIR "/config/terrain.yaml";
      out << line << "\n";
    }
    ASSERT_TRUE(frictional) << "plant.yaml's default contact is frictional";
  }
  dds::Participant p(kDomain);
  dds::Topic t(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, t, dds::qos::stream_history(4096));
  ControllerServices controllers(d, "frictional");
  test::ChildProcess plant(
      {PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "lockstep", "--initial", "walking", "--config", plant_config},
      log_path("frictional_plant.log"));
  unsigned step = 0, both_feet = 0, swing_off = 0, samples = 0;
  bool fallen = false;
  std::string model;
  double slip = 0, last_t = 0;
  const auto deadline = std::chrono::steady_clock::now() + 400s;
  while (step < kSteps && !fallen && std::chrono::steady_clock::now() < deadline) {
    truth.wait(100ms);
    while (auto g = truth.take()) {
      ++samples;
      fallen = fallen || g->fallen;
      step = std::max(step, g->step_index);
      model = std::string(g->contact_model, strnlen(g->contact_model, sizeof g->contact_model));
      const int st = g->stance == pivot_msg_LEG_RIGHT ? 0 : 1;
      if (g->feet[0].contact && g->feet[1].contact) ++both_feet;
      if (!g->feet[1 - st].contact) ++swing_off;
      if (g->feet[st].contact) slip += std::hypot(g->feet[st].velocity.x, g->feet[st].velocity.y) * std::max(0.0, g->sim_time - last_t);
      last_t = g->sim_time;
    }
  }
  EXPECT_FALSE(fallen) << plant.log();
  EXPECT_EQ(step, kSteps) << plant.log();
  EXPECT_EQ(model, "frictional");
  EXPECT_GT(swing_off, samples / 2) << "the swing foot is off the ground most of the time";
  EXPECT_GT(both_feet, 0u) << "double support at the impacts";
  std::printf("[ measured ] frictional lockstep over DDS: %u steps, %u samples, %u with both feet down, stance foot slip %.4f m\n", step,
              samples, both_feet, slip);
  EXPECT_EQ(plant.stop(), 0);
  controllers.stop();
}

// The MuJoCo plant (services/mujoco_plant, written against docs/hardware.md) driven by the
// unchanged stack over DDS in lockstep: 200 steps on MuJoCo's frictional ground, its own stance
// tracking and GroundTruth.
TEST(Stack, MujocoLockstepWalksTwoHundredSteps) {
  constexpr int kDomain = 146;
  constexpr unsigned kSteps = 200;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  dds::Topic t(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, t, dds::qos::stream_history(4096));
  ControllerServices controllers(d, "mujoco");
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_mujoco_plant", "--domain", d, "--clock", "lockstep", "--model", PIVOT_MJCF},
                           log_path("mujoco_plant.log"));
  unsigned step = 0, samples = 0, swing_off = 0, stance_off = 0;
  bool fallen = false;
  std::string model;
  double slip = 0, last_t = 0, min_period = 1e9, step_started = 0;
  const auto deadline = std::chrono::steady_clock::now() + 300s;
  while (step < kSteps && !fallen && std::chrono::steady_clock::now() < deadline) {
    truth.wait(100ms);
    while (auto g = truth.take()) {
      ++samples;
      fallen = fallen || g->fallen;
      if (g->step_index > step) {
        if (step > 0) min_period = std::min(min_period, g->sim_time - step_started);
        step_started = g->sim_time;
        step = g->step_index;
      }
      model = std::string(g->contact_model, strnlen(g->contact_model, sizeof g->contact_model));
      const int st = g->stance == pivot_msg_LEG_RIGHT ? 0 : 1;
      if (!g->feet[1 - st].contact) ++swing_off;
      if (!g->feet[st].contact) ++stance_off;
      if (g->feet[st].contact) slip += std::hypot(g->feet[st].velocity.x, g->feet[st].velocity.y) * std::max(0.0, g->sim_time - last_t);
      last_t = g->sim_time;
    }
  }
  EXPECT_FALSE(fallen) << plant.log();
  EXPECT_EQ(step, kSteps) << plant.log();
  EXPECT_EQ(model, "mujoco");
  EXPECT_GT(swing_off, samples / 2) << "the swing foot is off the ground most of the time";
  EXPECT_GT(min_period, 0.3) << "[s] no step shorter than most of a period: no stance switch on a bounce";
  std::printf(
      "[ measured ] MuJoCo lockstep over DDS: %u steps, %u samples, stance foot off the ground in %u, slip %.3f m, shortest step %.3f s\n",
      step, samples, stance_off, slip, min_period);
  EXPECT_EQ(plant.stop(), 0);
  controllers.stop();
}

// Blind walking on the MuJoCo plant (docs/results.md "Blind walking over terrain"): the MJCF made
// for a terrain file by pivot mjcf, the unchanged stack over DDS in lockstep with blind.yaml,
// never told the terrain.
struct MujocoTerrainWalk {
  unsigned steps = 0;
  bool fallen = false;
  double x = 0, z = 0;  // the stance foot at the end, world [m]
};

MujocoTerrainWalk mujoco_terrain_walk(int domain, const std::string& terrain, unsigned steps) {
  const std::string d = std::to_string(domain), tag = "mujoco_" + terrain;
  const std::string mjcf = log_path(tag + ".xml");
  EXPECT_EQ(std::system((PIVOT_BIN_DIR "/pivot_mjcf --terrain terrain/" + terrain + ".yaml -o " + mjcf + " > /dev/null").c_str()), 0);
  dds::Participant p(domain);
  dds::Topic t(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, t, dds::qos::stream_history(4096));
  ControllerServices controllers(d, tag, "", "", "blind");
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_mujoco_plant", "--domain", d, "--clock", "lockstep", "--model", mjcf},
                           log_path(tag + "_plant.log"));
  MujocoTerrainWalk w;
  const auto deadline = std::chrono::steady_clock::now() + 200s;
  while (w.steps < steps && !w.fallen && std::chrono::steady_clock::now() < deadline) {
    truth.wait(100ms);
    while (auto g = truth.take()) {
      w.fallen = w.fallen || g->fallen;
      w.steps = std::max(w.steps, static_cast<unsigned>(g->step_index));
      w.x = g->pivot_position.x;
      w.z = g->pivot_position.z;
    }
  }
  std::printf("[ measured ] MuJoCo, %s, blind.yaml, lockstep over DDS: %u steps%s, stance foot at x %.2f m, z %.3f m\n", terrain.c_str(),
              w.steps, w.fallen ? ", fell" : "", w.x, w.z);
  EXPECT_FALSE(w.fallen) << plant.log();
  EXPECT_EQ(plant.stop(), 0);
  controllers.stop();
  return w;
}

TEST(Stack, MujocoBlindWalksDownUnknownSteps) {
  const MujocoTerrainWalk w = mujoco_terrain_walk(201, "steps_down_5cm", 40);
  EXPECT_GE(w.steps, 40u);
  EXPECT_LT(w.z, -0.25 + 0.02) << "down at least five of the 5 cm steps (one every 2 m from x = 1.5 m)";
}

TEST(Stack, MujocoBlindWalksUpAnUnknownSlope) {
  const MujocoTerrainWalk w = mujoco_terrain_walk(202, "slope_up_10", 100);
  EXPECT_GE(w.steps, 100u);
  EXPECT_GT(w.z, 2.5) << "up the 10 degree slope from x = 1.5 m: the stance foot more than 2.5 m higher (14 m along it)";
}

TEST(Stack, LockstepWithSensorNoise) {
  // Plant with encoder quantisation, encoder-rate, gyro and accelerometer noise and gyro bias;
  // the estimator service filters qd. RMS errors of RobotState against GroundTruth by sample.
  constexpr int kDomain = 142;
  constexpr unsigned kSteps = 30;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  dds::Topic t(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Topic tr(p, &pivot_msg_RobotState_desc, "RobotState", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, t, dds::qos::stream_history(4096));
  dds::Reader<pivot_msg_RobotState> states(p, tr, dds::qos::stream_history(4096));
  ControllerServices controllers(d, "noise", PIVOT_TEST_CONFIG_DIR "/estimator_noise.yaml");
  test::ChildProcess plant(
      {PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "lockstep", "--config", PIVOT_TEST_CONFIG_DIR "/plant_noise.yaml"},
      log_path("noise_plant.log"));
  std::map<std::uint64_t, pivot_msg_GroundTruth> gt;
  Eigen::VectorXd se_q = Eigen::VectorXd::Zero(kNumQ), se_qd = Eigen::VectorXd::Zero(kNumQ);
  int n = 0, stance_mismatch = 0;
  unsigned step = 0;
  bool fallen = false;
  const auto deadline = std::chrono::steady_clock::now() + 200s;
  while (step < kSteps && !fallen && std::chrono::steady_clock::now() < deadline) {
    truth.wait(50ms);
    while (auto g = truth.take()) {
      gt[g->seq] = *g;
      step = std::max(step, g->step_index);
      fallen = fallen || g->fallen;
    }
    while (auto s = states.take()) {
      const auto it = gt.find(s->sensor_seq);
      if (it == gt.end()) continue;
      if (s->stance != it->second.stance) {
        ++stance_mismatch;
        continue;
      }
      for (int i = 0; i < kNumQ; ++i) {
        se_q(i) += std::pow(s->q[i] - it->second.q[i], 2);
        se_qd(i) += std::pow(s->qd[i] - it->second.qd[i], 2);
      }
      ++n;
    }
    while (gt.size() > 2000) gt.erase(gt.begin());
  }
  ASSERT_FALSE(fallen) << plant.log();
  ASSERT_GE(step, kSteps) << plant.log();
  EXPECT_EQ(stance_mismatch, 0);
  ASSERT_GT(n, 1000);
  const Eigen::VectorXd rms_q = (se_q / n).cwiseSqrt(), rms_qd = (se_qd / n).cwiseSqrt();
  std::ostringstream o;
  o << "q [rad] " << rms_q.transpose() << "\n  qd [rad/s] " << rms_qd.transpose();
  std::printf("[ measured ] lockstep stack with sensor noise, %u steps, RobotState vs GroundTruth RMS over %d samples:\n  %s\n", step, n,
              o.str().c_str());
  EXPECT_LT(rms_q.maxCoeff(), 1e-4);
  EXPECT_LT(rms_qd.maxCoeff(), 0.05);
  EXPECT_EQ(plant.stop(), 0);
}

TEST(Stack, LockstepOnTheModelPlant) {
  // The second plant (the paper's hybrid model: RK4 + impact map) with the stack unchanged.
  // Domain 213: 143 is the late-lane walk's, and ctest runs the two at once.
  constexpr int kDomain = 213;
  const std::string d = std::to_string(kDomain);
  dds::Participant p(kDomain);
  dds::Topic t(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(p, t, dds::qos::stream_history(4096));
  ControllerServices controllers(d, "model");
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "lockstep", "--engine", "model"},
                           log_path("model_plant.log"));
  unsigned step = 0;
  bool fallen = false;
  double min_fn = 1e9, t_end = 0;
  const auto deadline = std::chrono::steady_clock::now() + 200s;
  while (step < 30 && !fallen && std::chrono::steady_clock::now() < deadline) {
    truth.wait(50ms);
    while (auto g = truth.take()) {
      step = std::max(step, g->step_index);
      fallen = fallen || g->fallen;
      if (g->seq > 1) min_fn = std::min(min_fn, g->pivot_force.z);
      t_end = g->sim_time;
    }
  }
  ASSERT_FALSE(fallen) << plant.log();
  ASSERT_GE(step, 30u) << plant.log();
  EXPECT_GT(min_fn, 0);
  EXPECT_NE(plant.log().find("model plant"), std::string::npos);
  std::printf("[ measured ] stack on the model plant: 30 steps in %.2f s simulated, mean period %.4f s, min F_n %.1f N\n", t_end,
              t_end / step, min_fn);
  EXPECT_EQ(plant.stop(), 0);
}
