// pivot_sim: the ODE plant and the walking controller in one process (no DDS). Prints one line
// per step, writes DIR/recording.csv (every tick), DIR/steps.csv and DIR/summary.json.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "pivot/estimator/estimator_config.hpp"
#include "pivot/log.hpp"
#include "pivot/sim/run_folder.hpp"
#include "pivot/sim/run_statistics.hpp"
#include "pivot/sim/scheduled_push.hpp"
#include "pivot/cli/program_main.hpp"
#include "run_options.hpp"

using namespace pivot;

int main(int argc, char** argv) {
  log::service_name() = "sim";
  CLI::App app(
      "Walks the ODE plant with the mechanics-based controller in one process (no DDS). Writes DIR/recording.csv "
      "(every tick), DIR/steps.csv and DIR/summary.json.",
      "pivot_sim");
  int steps = 0;
  double seconds = 0;
  std::string initial = "walking", out, push_text, mpc_file = "mpc.yaml", estimator_file;
  long seed = -1;
  bool quiet = false, no_recording = false, estimator = false;
  double delay_ms = 0;
  analysis::SetupFlags flags;
  auto* steps_opt = app.add_option("--steps", steps, "walk this many steps (default 200)")->check(cli::PositiveInteger);
  app.add_option("--seconds", seconds, "walk this long [s]")->check(cli::Positive)->excludes(steps_opt);
  app.add_option("--initial", initial, "initial state (initial_states.yaml)")->capture_default_str();
  app.add_option("--seed", seed, "perturbs the initial state (joint velocities +-10 %, torso +-0.03 rad)")->check(cli::NonNegativeInteger);
  app.add_option("--out", out, "run folder (default run/DATE-TIME)");
  analysis::add_setup_flags(app, flags);
  app.add_option("--push", push_text,
                 "STEP,PHASE,DIRECTION_DEG,IMPULSE_NS: push the torso for 0.1 s, PHASE of the last period after impact STEP "
                 "(0 deg forward, 90 left; as pivot robustness)");
  app.add_option("--delay-ms", delay_ms,
                 "answers reach the plant this long after their sample [ms], judged as the plant service does (command "
                 "timeout, damping, the anticipated impact answer of mpc.yaml): the distributed loop's latency in one process")
      ->check(CLI::Range(0.0, 200.0));
  app.add_option("--mpc", mpc_file, "with --delay-ms: the MPC file whose impact_anticipation_s the answers carry")->capture_default_str();
  app.add_option("--noise", flags.noise, "sensor noise: a noise file (deploy/config/noise/*.yaml) over the plant file's physics.noise");
  app.add_flag("--estimator", estimator, "feed the controller from the state estimator on the plant's sensors (estimator.yaml)");
  app.add_option("--estimator-file", estimator_file, "--estimator with this estimator file's `estimator:` section");
  app.add_flag("--quiet", quiet, "no line per step");
  app.add_flag("--no-recording", no_recording, "no recording.csv");
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  const bool recording = !no_recording;
  const std::string& plant_robot = flags.plant_robot;
  const std::string plant_scale = analysis::joined(flags.plant_scale);
  if (steps <= 0 && seconds <= 0) steps = 200;
  if (out.empty()) out = analysis::default_run_dir();
  return cli::run_body("pivot_sim", [&] {
    const analysis::Setup setup = analysis::load_setup(flags);
    const BipedModel model(setup.robot), plant_model(setup.plant_robot);
    const InitialStates states = load_initial_states(resolve_config("initial_states.yaml"), model);
    const auto it = states.find(initial);
    if (it == states.end()) throw ConfigError("unknown initial state '" + initial + "'");
    CanonicalState start = it->second.state;
    if (seed >= 0) {
      std::mt19937 rng(static_cast<unsigned>(seed));
      start = perturbed_state(start, rng);
    }
    std::filesystem::create_directories(out);
    std::ofstream rec;
    if (recording) {
      rec.open(std::filesystem::path(out) / "recording.csv");
      write_recording_header(rec);
    }
    WalkingSimulation sim(model, plant_model, setup.plant, setup.controller, analysis::engine_of(flags));
    RunStatistics stats(setup.controller.gait, setup.plant.friction_coefficient);
    stats.set_robot(model.total_mass(), setup.robot.gravity);
    stats.set_contact(contact_model_name(sim.plant().config().contact));  // the model plant is pinned whatever plant.yaml says
    sim.on_tick = [&](const TickRecord& r) {
      stats.add_tick(r);
      if (recording) write_recording_row(rec, r);
    };
    if (estimator || !estimator_file.empty()) {
      const std::string file = resolve_config(estimator_file.empty() ? "estimator.yaml" : estimator_file);
      sim.use_estimator(load_estimator_config(YamlReader::from_file(file).child("estimator")));
    } else if (setup.plant.noise.enabled()) {
      std::printf("pivot sim: sensor noise is on, but the controller reads the exact state (--estimator reads the sensors)\n");
    }
    const CommandDelay delay = analysis::load_command_delay(delay_ms, flags.plant, mpc_file, setup.plant.dt());
    if (delay.ticks > 0) {
      sim.set_command_delay(delay);
      std::printf("pivot sim: answers reach the plant %d ticks after their sample (impact anticipation %g s)\n", delay.ticks,
                  delay.anticipation_s);
    }
    sim.reset(it->second.stance, start);
    std::optional<ScheduledPush> push;
    if (!push_text.empty()) {
      push.emplace(parse_push_spec(push_text), setup.plant.dt());
      push->poll(sim.plant(), false);
    }
    if (!plant_scale.empty() || !plant_robot.empty())
      std::printf("pivot sim: model error: the plant is %s%s%s, the controller robot.yaml\n",
                  plant_robot.empty() ? "robot.yaml" : plant_robot.c_str(), plant_scale.empty() ? "" : " scaled by ", plant_scale.c_str());
    std::printf("pivot sim: initial state '%s'%s, %s, output %s\n", initial.c_str(),
                seed >= 0 ? (" perturbed with seed " + std::to_string(seed)).c_str() : "",
                steps > 0 ? (std::to_string(steps) + " steps").c_str() : (std::to_string(seconds) + " s").c_str(), out.c_str());
    if (!quiet)
      std::printf("%5s %8s %9s %8s %8s %8s %8s %9s\n", "step", "t [s]", "length[m]", "x_c+[m]", "L_y/m", "y_c+[m]", "max|u|", "QP p50 ms");
    const auto wall0 = std::chrono::steady_clock::now();
    std::size_t qp_mark = 0;
    (void)qp_mark;
    while (!sim.plant().fallen()) {
      if (steps > 0 && sim.plant().step_index() >= static_cast<unsigned>(steps)) break;
      if (seconds > 0 && sim.plant().time() >= seconds) break;
      const StepEvents ev = sim.tick();
      if (push && push->poll(sim.plant(), ev.impact))
        std::printf("pivot sim: pushed at t = %.3f s (step %u): %s\n", sim.plant().time(), sim.plant().step_index(), push_text.c_str());
      if (ev.impact) {
        stats.add_impact(sim.plant(), sim.plant().model());  // the plant's truth
        const StepRecord& s = stats.steps().back();
        if (!quiet)
          std::printf("%5u %8.3f %9.3f %8.3f %8.3f %8.3f %8.1f %9.3f\n", s.index, s.t, s.length, s.xc, s.ly, s.yc, s.max_abs_u,
                      stats.qp_percentile_ms(50));
      }
      if (ev.fell) std::printf("FELL at t = %.3f s: %s\n", sim.plant().time(), sim.plant().fall_reason().c_str());
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const RunFolder folder(out);
    const std::string summary = folder.write_summary(
        stats, outcome_of(sim.plant()), wall,
        {{"controller", flags.controller},
         {"plant_file", flags.plant},
         {"plant_engine", flags.engine},
         {"initial_state", initial},
         {"seed", seed},
         {"push", push_text},
         {"estimator", estimator || !estimator_file.empty() ? (estimator_file.empty() ? "estimator.yaml" : estimator_file) : ""},
         {"noise", flags.noise},
         {"command_delay_ms", delay.ticks * setup.plant.dt() * 1e3},
         {"plant_robot", plant_robot},
         {"plant_scale", to_string(parse_robot_scales(plant_scale))},
         {"lip_speed_mps", lip_speed(setup.controller.gait, setup.robot.gravity)},
         {"qp_rate_hz", 1.0 / (setup.controller.qp_period_ticks * setup.controller.tick_s)}});
    folder.write_steps(stats.steps());
    if (const ArbiterCounters* c = sim.command_counters())
      std::printf(
          "pivot sim: delayed answers: %llu damping ticks (%llu watchdog, %llu previous stance), %llu impacts driven by the "
          "anticipated answer (%llu ticks), %llu answers refused as too old\n",
          static_cast<unsigned long long>(c->watchdog_ticks + c->stance_ticks), static_cast<unsigned long long>(c->watchdog_ticks),
          static_cast<unsigned long long>(c->stance_ticks), static_cast<unsigned long long>(c->anticipated_impacts),
          static_cast<unsigned long long>(c->anticipated_ticks), static_cast<unsigned long long>(c->refused_old));
    std::printf("\nsummary (%s/summary.json):\n%s", out.c_str(), summary.c_str());
    return sim.plant().fallen() ? 4 : 0;
  });
}
