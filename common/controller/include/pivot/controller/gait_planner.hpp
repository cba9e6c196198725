#pragma once
// The gait planner of Sec. IV-A/B: from the current (x_c, y_c, L_x, L_y) and the values at the
// start of the step, the LIP forward-horizon estimates (24)-(26), the lateral target (34), the
// pre-impact targets (20)-(23) and the desired trajectories of the outputs (19), all functions
// of the phase variable x_c: x_s^d, y_s^d linear, z_s^d the quadratic (27)-(30), z_c^d = z0.
#include <string>

#include "pivot/controller/gait_parameters.hpp"
#include "pivot/controller/lip.hpp"

namespace pivot {

// Values latched at the start of the step (just after impact), stance frame.
struct StepStart {
  double xc_plus = -0.18;     // x_c+ [m]
  double xs_plus = -0.39;     // swing foot at the start of the step [m]
  double ys_plus = 0.21;
};

// Current state used by the planner, stance frame, momenta per unit mass.
struct PlannerState {
  double xc = 0, yc = 0;   // [m]
  double lx = 0, ly = 0;   // L_x/m, L_y/m [m^2/s]
};

// A polynomial in x_c, highest power first, with its first two derivatives.
template <int N> struct PhasePolynomial {
  double k[N] = {};
  double value(double x) const { double v = 0; for (int i = 0; i < N; ++i) v = v * x + k[i]; return v; }
  double d1(double x) const { double v = 0; for (int i = 0; i < N - 1; ++i) v = v * x + (N - 1 - i) * k[i]; return v; }
  double d2(double x) const {
    double v = 0;
    for (int i = 0; i < N - 2; ++i) v = v * x + (N - 1 - i) * (N - 2 - i) * k[i];
    return v;
  }
};

struct GaitPlan {
  bool valid = false;
  std::string reason;          // why not valid (the plan then holds the last sensible numbers)
  double T = 0;                // time to impact, eq. (24) [s]
  double xL_minus = 0;         // eq. (25) [m]
  double yL_minus = 0;         // eq. (26), sign-corrected [m]
  double lx_minus = 0;         // predicted pre-impact L_x/m [m^2/s]
  double yc_star = 0;          // eq. (34), post-impact y_c of the next step in its own frame [m]
  double xs_target = 0;        // eq. (20) [m]
  double ys_target = 0;        // eq. (21) [m]
  double zc_dot_target = 0;    // eq. (23) [m/s]
  double xc_plus = 0;          // x_c at the start of this step [m]
  PhasePolynomial<2> xs_d;     // x_s^d(x_c)
  PhasePolynomial<2> ys_d;     // y_s^d(x_c)
  PhasePolynomial<3> zs_d;     // z_s^d(x_c), eqs. (27)-(30)
  PhasePolynomial<4> zc_d;     // z_c^d(x_c) (= z0)
};

GaitPlan plan_step(const GaitParameters& p, double gravity, const StepStart& start, const PlannerState& s);

}  // namespace pivot
