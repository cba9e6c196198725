// pivot_robustness: how much the walk withstands, as a map. For each controller configuration:
// the largest torso push per horizontal direction and step phase below which every push tried is
// recovered, and the same for the plant-only error of each robot parameter, both directions (a grid
// up to the first failure, then bisection: scan_largest_passing, pivot/sim/robustness.hpp).
// Each search is one job; jobs run in forked worker processes, --jobs at a time.
// Writes DIR/robustness.json.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "pivot/log.hpp"
#include "pivot/sim/robustness.hpp"
#include "pivot/cli/program_main.hpp"
#include "run_options.hpp"

using namespace pivot;

namespace {

struct Job {
  std::string config;  // controller file
  bool push = true;
  double direction_deg = 0, phase = 0;
  std::string parameter;
  int sign = 1;
};

struct Options {
  std::vector<std::string> controllers;
  int jobs = 2, directions = 8;
  std::vector<double> phases{0.0, 0.25, 0.5, 0.75};
  double duration = 0.1, max_impulse = 80, impulse_grid = 1.0, impulse_tolerance = 0.5;
  unsigned recover_steps = 10, model_steps = 20;
  std::vector<std::string> parameters{"torso_mass", "torso_com_height", "femur_mass", "femur_length", "tibia_mass", "tibia_length"};
  double max_error = 0.5, error_grid = 0.05, error_tolerance = 0.01;
  bool do_push = true, do_model = true;
  bool friction_cone = false;
  std::string plant = "plant.yaml";
  std::string contact;  // "": the plant file's
  unsigned push_step = 2;
  double delay_ms = 0;  // answers this late (pivot::CommandDelay)
};

// One search in this (child) process; its result as one JSON object.
std::string run_job(const Job& j, const Options& o, const TrialSetup& setup) {
  std::ostringstream r;
  r.precision(6);
  if (j.push) {
    PushSpec push;
    push.direction_rad = j.direction_deg * M_PI / 180;
    push.phase = j.phase;
    push.duration_s = o.duration;
    push.step = o.push_step;
    std::string last_reason;
    TrialOutcome at_limit;
    const Recovery rec{o.recover_steps, 2.0, o.friction_cone};
    const Bisection b = scan_largest_passing(
        [&](double impulse) {
          push.impulse_ns = impulse;
          const TrialOutcome t = push_trial(setup, push, rec);
          if (!t.recovered)
            last_reason = t.reason;
          else
            at_limit = t;
          return t.recovered;
        },
        o.impulse_grid, o.max_impulse, o.impulse_tolerance);
    r << "{\"direction_deg\": " << j.direction_deg << ", \"phase\": " << j.phase << ", \"recovered_ns\": " << b.largest_passing
      << ", \"failed_ns\": " << b.smallest_failing << ", \"beyond_range\": " << (b.reached_max ? "true" : "false")
      << ", \"grid_ns\": " << b.grid << ", \"trials\": " << b.trials << ", \"failure\": \"" << last_reason
      << "\", \"min_normal_force_n\": " << at_limit.min_normal_force << ", \"max_friction_ratio\": " << at_limit.max_friction_ratio << "}";
  } else {
    std::string last_reason;
    TrialOutcome at_limit;
    const Recovery rec{o.model_steps, 2.0, o.friction_cone};
    const Bisection b = scan_largest_passing(
        [&](double error) {
          const TrialOutcome t = model_error_trial(setup, {{j.parameter, 1 + j.sign * error}}, rec);
          if (!t.recovered)
            last_reason = t.reason;
          else
            at_limit = t;
          return t.recovered;
        },
        o.error_grid, o.max_error, o.error_tolerance);
    r << "{\"parameter\": \"" << j.parameter << "\", \"sign\": " << j.sign << ", \"tolerated\": " << b.largest_passing
      << ", \"failed\": " << b.smallest_failing << ", \"beyond_range\": " << (b.reached_max ? "true" : "false") << ", \"grid\": " << b.grid
      << ", \"trials\": " << b.trials << ", \"failure\": \"" << last_reason << "\", \"min_normal_force_n\": " << at_limit.min_normal_force
      << ", \"max_friction_ratio\": " << at_limit.max_friction_ratio << "}";
  }
  return r.str();
}

std::string describe(const Job& j) {
  char buf[160];
  if (j.push)
    std::snprintf(buf, sizeof buf, "%s push %3.0f deg phase %.2f", j.config.c_str(), j.direction_deg, j.phase);
  else
    std::snprintf(buf, sizeof buf, "%s %s %s", j.config.c_str(), j.parameter.c_str(), j.sign > 0 ? "+" : "-");
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "robustness";
  Options o;
  std::string out;
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  o.jobs = cores > 0 ? static_cast<int>(cores) : 1;
  CLI::App app(
      "Push envelope: for N directions (0 = forward, 90 = left) and each phase of a right-stance step, the largest "
      "torso impulse [N s] below which every impulse tried (--impulse-grid apart, then bisection) is followed by "
      "--recover-steps more steps. Model error: per robot parameter, the same for the factor error (plant only) over "
      "--model-steps steps. Searches in forked workers.",
      "pivot_robustness");
  bool no_push = false, no_model = false;
  app.add_option("--out", out, "run folder (default run/DATE-TIME-robustness)");
  app.add_option("--controller", o.controllers, "controller file, repeatable (default controller.yaml and paper.yaml)");
  app.add_option("--jobs", o.jobs, "worker processes (default: the cores)")->check(cli::PositiveInteger);
  app.add_option("--directions", o.directions, "push directions")->check(cli::PositiveInteger)->capture_default_str();
  app.add_option("--phases", o.phases, "phases of the step, comma-separated, each in [0, 1)")
      ->delimiter(',')
      ->check(cli::number_check(
          "[0,1)", [](double p) { return p >= 0 && p < 1; }, "a phase in [0, 1)"))
      ->capture_default_str();
  app.add_option("--duration", o.duration, "push duration [s]")->check(cli::Positive)->capture_default_str();
  app.add_option("--recover-steps", o.recover_steps, "steps to walk after the push")->check(cli::PositiveInteger)->capture_default_str();
  app.add_option("--max-impulse", o.max_impulse, "largest impulse tried [N s]")->check(cli::Positive)->capture_default_str();
  app.add_option("--impulse-grid", o.impulse_grid,
                 "impulses tried from this one up in steps of it, until the first failure; then bisection [N s]")
      ->check(cli::Positive)
      ->capture_default_str();
  app.add_option("--impulse-tolerance", o.impulse_tolerance, "bisection tolerance [N s]")->check(cli::Positive)->capture_default_str();
  app.add_option("--parameters", o.parameters, "robot parameters, comma-separated")->delimiter(',')->capture_default_str();
  app.add_option("--model-steps", o.model_steps, "steps a model error must walk")->check(cli::PositiveInteger)->capture_default_str();
  app.add_option("--max-error", o.max_error, "largest factor error tried, in (0, 1)")
      ->check(cli::number_check(
          "(0,1)", [](double e) { return e > 0 && e < 1; }, "a factor error in (0, 1)"))
      ->capture_default_str();
  app.add_option("--error-grid", o.error_grid, "factor errors tried from this one up in steps of it, until the first failure")
      ->check(cli::Positive)
      ->capture_default_str();
  app.add_option("--error-tolerance", o.error_tolerance, "bisection tolerance of the factor")->check(cli::Positive)->capture_default_str();
  app.add_flag("--no-push", no_push, "no push envelope");
  app.add_flag("--no-model", no_model, "no model-error tolerances");
  app.add_flag("--friction-cone", o.friction_cone,
               "recovered also needs the pivot force of a real point foot (F_n > 0, |F_t|/F_n <= mu) from the push on "
               "(the simulated pin holds whatever the force)");
  app.add_option("--plant", o.plant, "the plant.yaml whose physics the trials use (e.g. contact: frictional)")->capture_default_str();
  app.add_option("--contact", o.contact, "pinned | frictional: the ODE plant's foot contact, over the plant file's")
      ->check(CLI::IsMember({"pinned", "frictional"}));
  app.add_option("--delay-ms", o.delay_ms,
                 "answers reach the plant this long after their sample [ms], as pivot sim --delay-ms (the plant's arbiter, mpc.yaml's "
                 "impact anticipation)")
      ->check(CLI::Range(0.0, 200.0));
  app.add_option("--push-step", o.push_step, "push in the stance after N impacts (even: a right stance; 20 for the converged orbit)")
      ->check(cli::NonNegativeInteger)
      ->capture_default_str();
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  o.do_push = !no_push;
  o.do_model = !no_model;
  if (o.controllers.empty()) o.controllers = {"controller.yaml", "paper.yaml"};
  if (out.empty()) out = analysis::default_run_dir() + "-robustness";
  return cli::run_body("pivot_robustness", [&] {
    if (o.push_step % 2 != 0) throw cli::UsageError("--push-step must be even (a right stance)");
    for (const std::string& p : o.parameters) {  // names checked before any work
      try {
        parse_robot_scales(p + "=1");
      } catch (const std::invalid_argument& e) {
        throw cli::UsageError(std::string("--parameters: ") + e.what());
      }
    }
    std::map<std::string, TrialSetup> setups;
    for (const std::string& c : o.controllers) {
      const analysis::Setup s = analysis::load_setup(c, o.plant);
      TrialSetup t;
      t.robot = s.robot;
      t.plant = s.plant;
      if (!o.contact.empty()) t.plant.contact = o.contact == "pinned" ? ContactModel::Pinned : ContactModel::Frictional;
      t.controller = s.controller;
      const BipedModel model(s.robot);
      const InitialStates states = load_initial_states(resolve_config("initial_states.yaml"), model);
      t.stance = states.at("walking").stance;
      t.start = states.at("walking").state;
      t.delay = analysis::load_command_delay(o.delay_ms, o.plant, "mpc.yaml", t.plant.dt());
      setups[c] = t;
    }
    std::vector<Job> jobs;
    for (const std::string& c : o.controllers) {
      if (o.do_push)
        for (double ph : o.phases)
          for (int d = 0; d < o.directions; ++d) jobs.push_back({c, true, 360.0 * d / o.directions, ph, "", 1});
      if (o.do_model)
        for (const std::string& p : o.parameters)
          for (int sign : {-1, 1}) jobs.push_back({c, false, 0, 0, p, sign});
    }
    std::filesystem::create_directories(out);
    std::printf("pivot robustness: %zu bisections (%zu configurations) on %d worker processes -> %s/robustness.json\n", jobs.size(),
                o.controllers.size(), o.jobs, out.c_str());
    std::fflush(stdout);
    std::vector<std::string> results(jobs.size());
    std::map<pid_t, std::pair<std::size_t, int>> running;  // pid -> (job, read end of its pipe)
    std::size_t next = 0, done = 0;
    int failures = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (done < jobs.size()) {
      while (next < jobs.size() && static_cast<int>(running.size()) < o.jobs) {
        int fd[2];
        if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
        std::fflush(stdout);
        const pid_t pid = fork();
        if (pid < 0) throw std::runtime_error("fork failed");
        if (pid == 0) {
          close(fd[0]);
          int rc = 0;
          std::string r;
          try {
            r = run_job(jobs[next], o, setups.at(jobs[next].config));
          } catch (const std::exception& e) {
            r = std::string("error: ") + e.what();
            rc = 1;
          }
          for (std::size_t w = 0; w < r.size();) {
            const ssize_t n = write(fd[1], r.data() + w, r.size() - w);
            if (n <= 0) break;
            w += static_cast<std::size_t>(n);
          }
          close(fd[1]);
          _exit(rc);
        }
        close(fd[1]);
        running[pid] = {next, fd[0]};
        ++next;
      }
      int status = 0;
      const pid_t pid = wait(&status);
      if (pid < 0) throw std::runtime_error("wait failed");
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      const auto [job, rfd] = it->second;
      running.erase(it);
      std::string r;
      char buf[4096];
      for (ssize_t n; (n = read(rfd, buf, sizeof buf)) > 0;) r.append(buf, static_cast<std::size_t>(n));
      close(rfd);
      ++done;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || r.empty() || r[0] != '{') {
        ++failures;
        std::printf("[%3zu/%zu] %-48s FAILED: %s\n", done, jobs.size(), describe(jobs[job]).c_str(), r.empty() ? "no result" : r.c_str());
        r = "null";
      } else {
        std::printf("[%3zu/%zu] %-48s %s   (%.0f s, ~%.0f s left)\n", done, jobs.size(), describe(jobs[job]).c_str(), r.c_str(), elapsed,
                    elapsed / done * (jobs.size() - done));
      }
      std::fflush(stdout);
      results[job] = r;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ofstream f(std::filesystem::path(out) / "robustness.json");
    f << "{\n  \"wall_s\": " << wall << ", \"jobs\": " << o.jobs << ", \"command_delay_ms\": " << o.delay_ms << ", \"contact\": \""
      << contact_model_name(setups.begin()->second.plant.contact) << "\",\n  \"push\": {\"body\": \"torso\", \"duration_s\": " << o.duration
      << ", \"step\": " << o.push_step << ", \"stance\": \"right\", \"recover_steps\": " << o.recover_steps
      << ", \"friction_cone\": " << (o.friction_cone ? "true" : "false") << ", \"max_impulse_ns\": " << o.max_impulse
      << ", \"grid_ns\": " << o.impulse_grid << ", \"tolerance_ns\": " << o.impulse_tolerance
      << ", \"direction\": \"0 deg forward, 90 deg to the robot's left\"},\n"
      << "  \"model_error\": {\"steps\": " << o.model_steps << ", \"max_error\": " << o.max_error << ", \"grid\": " << o.error_grid
      << ", \"tolerance\": " << o.error_tolerance
      << ", \"meaning\": \"the plant's parameter times (1 + sign * tolerated); the controller keeps robot.yaml\"},\n"
      << "  \"configurations\": [\n";
    for (std::size_t c = 0; c < o.controllers.size(); ++c) {
      f << "    {\"controller\": \"" << o.controllers[c] << "\",\n     \"pushes\": [";
      bool first = true;
      for (std::size_t j = 0; j < jobs.size(); ++j)
        if (jobs[j].config == o.controllers[c] && jobs[j].push) {
          f << (first ? "\n       " : ",\n       ") << results[j];
          first = false;
        }
      f << "],\n     \"model_errors\": [";
      first = true;
      for (std::size_t j = 0; j < jobs.size(); ++j)
        if (jobs[j].config == o.controllers[c] && !jobs[j].push) {
          f << (first ? "\n       " : ",\n       ") << results[j];
          first = false;
        }
      f << "]}" << (c + 1 < o.controllers.size() ? "," : "") << "\n";
    }
    f << "  ]\n}\n";
    std::printf("pivot robustness: %zu bisections in %.0f s (%d failed) -> %s/robustness.json\n", jobs.size(), wall, failures, out.c_str());
    return failures ? 1 : 0;
  });
}
