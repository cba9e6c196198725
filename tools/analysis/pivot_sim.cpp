// pivot_sim: the ODE plant and the walking controller in one process (no DDS). Prints one line
// per step, writes DIR/recording.csv (every tick), DIR/steps.csv and DIR/summary.json.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "pivot/log.hpp"
#include "pivot/sim/run_statistics.hpp"
#include "run_options.hpp"

using namespace pivot;

namespace {

void usage() {
  std::cerr << "usage: pivot_sim [--steps N | --seconds S] [--initial NAME] [--seed N] [--out DIR]\n"
               "                 [--controller FILE] [--plant FILE] [--engine ode|model] [--estimator] [--quiet] [--no-recording]\n"
               "                 [--plant-robot FILE] [--plant-scale LIST] [--speed V]\n"
               "  Walks the ODE plant with the mechanics-based controller in one process.\n"
            << analysis::plant_robot_usage()
            << "  --seed N perturbs the initial state (joint velocities +-10 %, torso +-0.03 rad).\n"
               "  --estimator feeds the controller from the state estimator on the plant's sensors.\n"
               "  --speed V sets L_y* and L_y- for the LIP speed V [m/s] (as pivot gait --speed).\n";
}

}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "sim";
  int steps = 0;
  double seconds = 0;
  std::string initial = "walking", out, controller = "controller.yaml", plant_cfg = "plant.yaml";
  long seed = -1;
  double speed = 0;
  bool quiet = false, recording = true, estimator = false;
  std::string engine_name = "ode", plant_robot, plant_scale;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "pivot_sim: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--steps")
        steps = std::stoi(value());
      else if (a == "--seconds")
        seconds = std::stod(value());
      else if (a == "--initial")
        initial = value();
      else if (a == "--seed")
        seed = std::stol(value());
      else if (a == "--out")
        out = value();
      else if (a == "--controller")
        controller = value();
      else if (a == "--plant")
        plant_cfg = value();
      else if (a == "--quiet")
        quiet = true;
      else if (a == "--no-recording")
        recording = false;
      else if (a == "--estimator")
        estimator = true;
      else if (a == "--engine")
        engine_name = value();
      else if (a == "--plant-robot")
        plant_robot = value();
      else if (a == "--speed")
        speed = std::stod(value());
      else if (a == "--plant-scale")
        plant_scale += (plant_scale.empty() ? "" : ",") + value();
      else if (a == "-h" || a == "--help") {
        usage();
        return 0;
      } else {
        std::cerr << "pivot_sim: unknown argument '" << a << "'\n";
        usage();
        return 2;
      }
    } catch (const std::logic_error&) {
      std::cerr << "pivot_sim: bad value for " << a << "\n";
      return 2;
    }
  }
  if (steps <= 0 && seconds <= 0) steps = 200;
  if (steps < 0 || seconds < 0) {
    std::cerr << "pivot_sim: --steps and --seconds must be positive\n";
    return 2;
  }
  if (out.empty()) out = analysis::default_run_dir();
  try {
    analysis::Setup setup = analysis::load_setup(controller, plant_cfg);
    analysis::set_plant_robot(setup, plant_robot, plant_scale);
    if (speed > 0) analysis::set_speed(setup, speed);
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
    if (engine_name != "ode" && engine_name != "model") throw ConfigError("--engine must be 'ode' or 'model'");
    WalkingSimulation sim(model, plant_model, setup.plant, setup.controller,
                          engine_name == "model" ? PlantEngine::Model : PlantEngine::Ode);
    RunStatistics stats(setup.controller.gait, setup.plant.friction_coefficient);
    stats.set_contact(contact_model_name(setup.plant.contact));
    sim.on_tick = [&](const TickRecord& r) {
      stats.add_tick(r);
      if (recording) write_recording_row(rec, r);
    };
    if (estimator) sim.use_estimator(EstimatorConfig{});
    sim.reset(it->second.stance, start);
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
    const std::string summary = stats.summary_json(
        outcome_of(sim.plant()), wall,
        ",\n  \"initial_state\": \"" + initial + "\",\n  \"seed\": " + std::to_string(seed) + ",\n  \"plant_robot\": \"" + plant_robot +
            "\",\n  \"plant_scale\": \"" + to_string(parse_robot_scales(plant_scale)) + "\"" +
            ",\n  \"lip_speed_mps\": " + std::to_string(lip_speed(setup.controller.gait, setup.robot.gravity)) +
            ",\n  \"qp_rate_hz\": " + std::to_string(1.0 / (setup.controller.qp_period_ticks * setup.controller.tick_s)));
    std::ofstream(std::filesystem::path(out) / "summary.json") << summary;
    std::ofstream sf(std::filesystem::path(out) / "steps.csv");
    sf << "step,t,xc,yc,lx,ly,period,length,max_abs_u,pivot_x,pivot_y,pivot_z\n";
    for (const StepRecord& s : stats.steps())
      sf << s.index << ',' << s.t << ',' << s.xc << ',' << s.yc << ',' << s.lx << ',' << s.ly << ',' << s.period << ',' << s.length << ','
         << s.max_abs_u << ',' << s.pivot.x() << ',' << s.pivot.y() << ',' << s.pivot.z() << '\n';
    std::printf("\nsummary (%s/summary.json):\n%s", out.c_str(), summary.c_str());
    return sim.plant().fallen() ? 4 : 0;
  } catch (const ConfigError& e) {
    log::error("configuration error: ", e.what());
    return 3;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return 1;
  }
}
