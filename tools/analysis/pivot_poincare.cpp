// pivot_poincare: stability of the walking orbit. The Poincare section is the post-impact state
// (q+, qd+) in the stance frame (16 numbers; the mirrored frames make the step-to-step map the
// same for both legs). Finds the fixed point (iteration, then Newton on P(x) - x), computes the
// Jacobian of P by central finite differences and prints its eigenvalues.
#include <complex>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "pivot/log.hpp"
#include "pivot/sim/walking_simulation.hpp"
#include "pivot/cli/program_main.hpp"
#include "run_options.hpp"

using namespace pivot;

namespace {

constexpr int kDim = 2 * kNumQ;

Eigen::VectorXd pack(const CanonicalState& s) {
  Eigen::VectorXd x(kDim);
  x << s.q, s.qd;
  return x;
}
CanonicalState unpack(const Eigen::VectorXd& x) {
  CanonicalState s;
  s.q = x.head(kNumQ);
  s.qd = x.tail(kNumQ);
  return s;
}

// P^period: `period` steps of the walking simulation from a post-impact state.
class StepMap {
 public:
  StepMap(const BipedModel& m, const PlantConfig& p, const ControllerConfig& c, PlantEngine e) : sim_(m, p, c, e) {}
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) {
    Eigen::VectorXd y = x;
    for (int k = 0; k < period; ++k) {
      ++evaluations;
      sim_.reset(Leg::Right, unpack(y));
      const auto next = sim_.run_to_impact(3.0);
      if (!next) throw std::runtime_error("the step from this state did not end in an impact: " + sim_.plant().fall_reason());
      y = pack(*next);
    }
    return y;
  }
  int evaluations = 0;
  int period = 1;

 private:
  WalkingSimulation sim_;
};

Eigen::MatrixXd jacobian(StepMap& P, const Eigen::VectorXd& x, double delta) {
  Eigen::MatrixXd J(kDim, kDim);
  for (int i = 0; i < kDim; ++i) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(kDim);
    e(i) = delta;
    J.col(i) = (P(x + e) - P(x - e)) / (2 * delta);
    std::fprintf(stderr, "\r  Jacobian column %2d/%d", i + 1, kDim);
  }
  std::fprintf(stderr, "\r                          \r");
  return J;
}

}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "poincare";
  CLI::App app(
      "The step-to-step (Poincare) map of the walk: its fixed point by iteration and Newton steps, its Jacobian by "
      "central differences and the eigenvalues (the orbit's stability).",
      "pivot_poincare");
  std::string out, initial = "walking";
  int iterations = 30, newton = 1;
  double delta = 1e-4;
  analysis::SetupFlags flags;
  app.add_option("--out", out, "run folder (default run/DATE-TIME)");
  app.add_option("--iterations", iterations, "iterations of the map before Newton")->check(cli::NonNegativeInteger)->capture_default_str();
  app.add_option("--newton", newton, "Newton steps on the fixed point")->check(cli::NonNegativeInteger)->capture_default_str();
  app.add_option("--delta", delta, "central-difference step of the Jacobian")->check(cli::Positive)->capture_default_str();
  app.add_option("--initial", initial, "initial state (initial_states.yaml)")->capture_default_str();
  analysis::add_setup_flags(app, flags, false);
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  if (out.empty()) out = analysis::default_run_dir();
  return cli::run_body("pivot_poincare", [&] {
    analysis::Setup setup = analysis::load_setup(flags);
    if (setup.plant.contact == ContactModel::Frictional && flags.contact.empty()) {
      // The section is the 16 numbers of the canonical state: a frictional foot's contact state
      // (penetration, slip) is not in it, and from its own reset that map does not return.
      setup.plant.contact = ContactModel::Pinned;
      std::printf("pivot poincare: the map of the pinned plant (the section holds no contact state; --contact frictional to try)\n");
    }
    const BipedModel model(setup.robot);
    const InitialStates states = load_initial_states(resolve_config("initial_states.yaml"), model);
    if (!states.count(initial)) throw ConfigError("unknown initial state '" + initial + "'");
    StepMap P(model, setup.plant, setup.controller, analysis::engine_of(flags));
    Eigen::VectorXd x = pack(states.at(initial).state);
    std::printf("pivot poincare: iterating the step-to-step map %d times from '%s'\n", iterations, initial.c_str());
    for (int k = 0; k < iterations; ++k) {
      const Eigen::VectorXd y = P(x);
      std::printf("  step %2d  |P(x) - x| = %.3e\n", k + 1, (y - x).norm());
      x = y;
    }
    // Period of the orbit: a flip (period-doubling) of the step-to-step map shows as P(x) != x
    // but P(P(x)) = x. Then the return map of the orbit is P^2.
    {
      const Eigen::VectorXd p1 = P(x), p2 = P(p1);
      const double r1 = (p1 - x).norm(), r2 = (p2 - x).norm();
      if (r2 < 0.1 * r1 && r1 > 1e-3) {
        P.period = 2;
        std::printf(
            "  |P(x) - x| = %.3e but |P(P(x)) - x| = %.3e: a period-2 orbit (left and right steps differ);\n"
            "  analysing its return map P^2\n",
            r1, r2);
      }
    }
    // Converge on the orbit by iterating its return map, then polish with Newton steps on
    // P(x) - x that are kept only when they reduce the residual.
    double residual = (P(x) - x).norm();
    for (int k = 0; k < 40 && residual > 1e-7; ++k) {
      const Eigen::VectorXd y = P(x);
      residual = (P(y) - y).norm();
      x = y;
      std::printf("  return map %2d  |P(x) - x| = %.3e\n", k + 1, residual);
    }
    Eigen::MatrixXd J;
    for (int k = 0; k < newton && residual > 1e-9; ++k) {
      J = jacobian(P, x, delta);
      const Eigen::VectorXd r = P(x) - x;
      const Eigen::VectorXd step = (J - Eigen::MatrixXd::Identity(kDim, kDim)).fullPivLu().solve(r);
      const Eigen::VectorXd x_new = x - step;
      const double res_new = (P(x_new) - x_new).norm();
      std::printf("  Newton %d: |P(x) - x| %.3e -> %.3e%s\n", k + 1, r.norm(), res_new, res_new < r.norm() ? "" : " (rejected)");
      if (res_new >= r.norm()) break;
      x = x_new;
      residual = res_new;
    }
    residual = (P(x) - x).norm();
    J = jacobian(P, x, delta);
    const Eigen::EigenSolver<Eigen::MatrixXd> es(J);
    std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + kDim);
    std::sort(ev.begin(), ev.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
    const double max_abs = std::abs(ev.front());
    std::printf("\norbit period: %d step(s); fixed point residual |P(x*) - x*| = %.3e (%d step evaluations)\n", P.period, residual,
                P.evaluations);
    std::printf("eigenvalues of the Poincare map's Jacobian (by magnitude):\n");
    for (const auto& l : ev) std::printf("  %+.5f %+.5fi   |%.5f|\n", l.real(), l.imag(), std::abs(l));
    std::printf("max |lambda| = %.4f  -> %s\n", max_abs, max_abs < 1 ? "locally exponentially stable orbit" : "NOT stable");
    const Eigen::Vector3d c = model.com<double>(x.head(kNumQ));
    const Eigen::Vector3d L = model.angular_momentum<double>(x.head(kNumQ), x.tail(kNumQ)) / model.total_mass();
    std::printf("fixed point: x_c+ = %.4f m, y_c+ = %.4f m, z_c+ = %.4f m, L_x+/m = %.4f, L_y+/m = %.4f m^2/s\n", c.x(), c.y(), c.z(),
                L.x(), L.y());
    std::filesystem::create_directories(out);
    std::ofstream j(std::filesystem::path(out) / "poincare.json");
    j.precision(9);
    j << "{\n  \"eigenvalues\": [";
    for (std::size_t i = 0; i < ev.size(); ++i) j << (i ? ", " : "") << "[" << ev[i].real() << ", " << ev[i].imag() << "]";
    j << "],\n  \"max_abs_eig\": " << max_abs << ",\n  \"orbit_period_steps\": " << P.period << ",\n  \"fixed_point\": {\"q\": [";
    for (int i = 0; i < kNumQ; ++i) j << (i ? ", " : "") << x(i);
    j << "], \"qd\": [";
    for (int i = 0; i < kNumQ; ++i) j << (i ? ", " : "") << x(kNumQ + i);
    j << "], \"xc\": " << c.x() << ", \"yc\": " << c.y() << ", \"zc\": " << c.z() << ", \"Lx_per_m\": " << L.x()
      << ", \"Ly_per_m\": " << L.y() << "},\n  \"fixed_point_residual\": " << residual << ",\n  \"fd_delta\": " << delta
      << ",\n  \"step_evaluations\": " << P.evaluations << ",\n  \"contact\": \"" << contact_model_name(setup.plant.contact) << "\"\n}\n";
    std::printf("wrote %s/poincare.json\n", out.c_str());
    return max_abs < 1 ? 0 : 5;
  });
}
