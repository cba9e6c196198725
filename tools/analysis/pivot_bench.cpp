// pivot_bench: compute costs of the stack's parts on this machine, printed as a table and
// written to DIR/bench.json: ODE step, estimator, planner, MPC tick, the QP in the formulation
// in use (closed form / Ipopt) and, on the same problems, the literal dense QP of [PA eq. 33]
// solved by Ipopt as a baseline. Timing is informative, never a pass/fail criterion.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "pivot/log.hpp"
#include "pivot/plant/ode_plant.hpp"
#include "pivot/sim/walking_simulation.hpp"
#include "run_options.hpp"

using namespace pivot;
using Clock = std::chrono::steady_clock;

namespace {

struct Series {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double pct(double p) const {
    if (v.empty()) return 0;
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    return s[std::min(s.size() - 1, static_cast<std::size_t>(p / 100 * (s.size() - 1) + 0.5))];
  }
};

double us_since(Clock::time_point t0) { return std::chrono::duration<double, std::micro>(Clock::now() - t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "bench";
  std::string out = "run/bench";
  int steps = 20;
  CLI::App app("The one-process wiring timed stage by stage (estimator, planner, MPC, QP formulations), with figures.", "pivot_bench");
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--steps", steps, "walking steps")->check(cli::PositiveInteger)->capture_default_str();
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  try {
    const analysis::Setup setup = analysis::load_setup("controller.yaml", "plant.yaml");
    const BipedModel model(setup.robot);
    const CanonicalState start = load_initial_states(resolve_config("initial_states.yaml"), model).at("walking").state;
    OdePlant plant(model, setup.plant);
    StanceFrame f;
    plant.reset(f, start.q, start.qd);
    StateEstimator estimator(model, EstimatorConfig{}, Leg::Right);
    GaitPlannerStage planner(model, setup.controller.gait);
    MpcStage mpc(model, setup.controller);
    MpcSolver dense(setup.controller.mpc);
    Series ode, est, plan, tick, qp_used, qp_closed, qp_ipopt, qp_dense, it_ipopt, it_dense, horizon;
    // Scaling with the horizon N = ceil(T / dT): both formulations binned by N.
    constexpr int kBins = 5, kBinWidth = 5;
    Series used_by_n[kBins], dense_by_n[kBins];
    auto bin = [&](int n) { return std::min(kBins - 1, std::max(0, (n - 1) / kBinWidth)); };
    std::printf("pivot bench: %d walking steps of the one-process wiring (estimator included)\n", steps);
    int dense_every = 0;
    while (plant.step_index() < static_cast<unsigned>(steps) && !plant.fallen()) {
      auto t0 = Clock::now();
      const Estimate e = estimator.update(plant.sensors());
      est.add(us_since(t0));
      t0 = Clock::now();
      const GaitPlan p = planner.update(plant.time(), e.step_index, e.state.q, e.state.qd);
      plan.add(us_since(t0));
      t0 = Clock::now();
      const ControlStep c = mpc.update(plant.time(), e.step_index, e.state.q, e.state.qd, p, planner.step_start());
      tick.add(us_since(t0));
      if (c.solved) {
        qp_used.add(c.mpc.solve_time_us);
        horizon.add(c.mpc.horizon);
        used_by_n[bin(c.mpc.horizon)].add(c.mpc.solve_time_us);
        if (c.mpc.status == MpcStatus::ClosedForm)
          qp_closed.add(c.mpc.solve_time_us);
        else {
          qp_ipopt.add(c.mpc.solve_time_us);
          it_ipopt.add(c.mpc.iterations);
        }
        // The literal dense QP of [PA eq. 33] with Ipopt on the same problem (every 10th solve).
        if (dense_every++ % 10 == 0) {
          const MpcSolution d = dense.solve_with_ipopt(mpc.mpc_problem(c.outputs, p));
          qp_dense.add(d.solve_time_us);
          it_dense.add(d.iterations);
          dense_by_n[bin(c.mpc.horizon)].add(d.solve_time_us);
        }
      }
      t0 = Clock::now();
      plant.step(physical_from_actuated(c.u, e.stance));
      ode.add(us_since(t0));
    }
    struct Row {
      const char* name;
      const Series* s;
      const char* unit;
    };
    const Row rows[] = {{"ode_step_us", &ode, "us"},
                        {"estimator_us", &est, "us"},
                        {"planner_us", &plan, "us"},
                        {"mpc_tick_us", &tick, "us"},
                        {"qp_us", &qp_used, "us"},
                        {"qp_closed_form_us", &qp_closed, "us"},
                        {"qp_bounded_us", &qp_ipopt, "us"},
                        {"qp_bounded_iterations", &it_ipopt, ""},
                        {"qp_dense_ipopt_us", &qp_dense, "us"},
                        {"qp_dense_ipopt_iterations", &it_dense, ""},
                        {"qp_horizon_N", &horizon, ""}};
    std::printf("%-28s %10s %10s %10s %8s\n", "figure", "p50", "p99", "max", "count");
    std::filesystem::create_directories(out);
    std::ofstream j(std::filesystem::path(out) / "bench.json");
    j << "{\n";
    bool first = true;
    for (const Row& r : rows) {
      std::printf("%-28s %10.2f %10.2f %10.2f %8zu\n", r.name, r.s->pct(50), r.s->pct(99), r.s->pct(100), r.s->v.size());
      j << (first ? "" : ",\n") << "  \"" << r.name << "\": {\"p50\": " << r.s->pct(50) << ", \"p99\": " << r.s->pct(99)
        << ", \"max\": " << r.s->pct(100) << ", \"count\": " << r.s->v.size() << "}";
      first = false;
    }
    std::printf("\nQP time by horizon N (p50 us): %-10s %12s %16s\n", "N", "in use", "dense Ipopt (33)");
    j << ",\n  \"qp_by_horizon\": [";
    for (int b = 0; b < kBins; ++b) {
      const int lo = b * kBinWidth + 1, hi = b == kBins - 1 ? 99 : (b + 1) * kBinWidth;
      std::printf("                              %3d-%-6d %12.2f %16.2f   (%zu / %zu solves)\n", lo, hi, used_by_n[b].pct(50),
                  dense_by_n[b].pct(50), used_by_n[b].v.size(), dense_by_n[b].v.size());
      j << (b ? ", " : "") << "{\"N_min\": " << lo << ", \"N_max\": " << hi << ", \"in_use_p50_us\": " << used_by_n[b].pct(50)
        << ", \"dense_ipopt_p50_us\": " << dense_by_n[b].pct(50) << ", \"count\": " << used_by_n[b].v.size() << "}";
    }
    j << "]";
    j << ",\n  \"walking_steps\": " << plant.step_index() << ",\n  \"fallen\": " << (plant.fallen() ? "true" : "false") << "\n}\n";
    std::printf("wrote %s/bench.json\n", out.c_str());
    return 0;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return 1;
  }
}
