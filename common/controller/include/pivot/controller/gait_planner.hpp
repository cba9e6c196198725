#pragma once
// The gait planner of Sec. IV-A/B: from the current (x_c, y_c, L_x, L_y) and the values at the
// start of the step, the LIP forward-horizon estimates [PA eq. 24] [PA eq. 25] [PA eq. 26], the lateral target [PA eq. 34], the
// pre-impact targets [PA eq. 20] [PA eq. 21] [PA eq. 22] [PA eq. 23] and the desired trajectories of the outputs [PA eq. 19], all functions
// of the phase variable x_c: x_s^d, y_s^d linear, z_s^d the quadratic [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30], z_c^d = z0.
#include <string>

#include "pivot/controller/gait_parameters.hpp"
#include "pivot/controller/lip.hpp"

namespace pivot {

// Values latched at the start of the step (just after impact), stance frame.
struct StepStart {
  double xc_plus = -0.18;  // x_c+ [m]
  double xs_plus = -0.39;  // swing foot at the start of the step [m]
  double ys_plus = 0.21;
};

// Current state used by the planner, stance frame, momenta per unit mass.
template <class S>
struct PlannerStateT {
  S xc = S(0), yc = S(0);  // [m]
  S lx = S(0), ly = S(0);  // L_x/m, L_y/m [m^2/s]
};
using PlannerState = PlannerStateT<double>;

// A polynomial in x_c, highest power first, with its first two derivatives.
template <int N, class S = double>
struct PhasePolynomial {
  S k[N];
  PhasePolynomial() {
    for (auto& c : k) c = S(0);  // AutoDiff scalars are not zeroed by value-initialisation
  }
  S value(const S& x) const {
    S v = S(0);
    for (int i = 0; i < N; ++i) v = v * x + k[i];
    return v;
  }
  S d1(const S& x) const {
    S v = S(0);
    for (int i = 0; i < N - 1; ++i) v = v * x + S(N - 1 - i) * k[i];
    return v;
  }
  S d2(const S& x) const {
    S v = S(0);
    for (int i = 0; i < N - 2; ++i) v = v * x + S((N - 1 - i) * (N - 2 - i)) * k[i];
    return v;
  }
};

template <class S>
struct GaitPlanT {
  bool valid = false;
  std::string reason;          // why not valid (the plan then holds the last sensible numbers)
  S T = S(0);                  // time to impact, [PA eq. 24] [s]
  S xL_minus = S(0);           // [PA eq. 25] [m]
  S yL_minus = S(0);           // [PA eq. 26], sign-corrected [m]
  S lx_minus = S(0);           // predicted pre-impact L_x/m [m^2/s]
  S yc_star = S(0);            // post-impact y_c of the next step in its own frame, [PA eq. 34] [m]
  S xs_target = S(0);          // [PA eq. 20] [m]
  S ys_target = S(0);          // [PA eq. 21] [m]
  S zc_dot_target = S(0);      // [PA eq. 23] [m/s]
  double xc_plus = 0;          // x_c at the start of this step [m]
  PhasePolynomial<2, S> xs_d;  // x_s^d(x_c)
  PhasePolynomial<2, S> ys_d;  // y_s^d(x_c)
  PhasePolynomial<3, S> zs_d;  // z_s^d(x_c), [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30]
  PhasePolynomial<4, S> zc_d;  // z_c^d(x_c) (= z0)
};
using GaitPlan = GaitPlanT<double>;

template <class S>
GaitPlanT<S> plan_step(const GaitParameters& p, double gravity, const StepStart& start, const PlannerStateT<S>& s);

}  // namespace pivot

#include "pivot/controller/gait_planner_impl.hpp"
