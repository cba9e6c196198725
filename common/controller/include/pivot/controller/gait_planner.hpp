#pragma once
// The gait planner of Sec. IV-A/B: from the current (x_c, y_c, L_x, L_y) and the values at the
// start of the step, the LIP forward-horizon estimates [PA eq. 24] [PA eq. 25] [PA eq. 26], the lateral target [PA eq. 34], the
// pre-impact targets [PA eq. 20] [PA eq. 21] [PA eq. 22] [PA eq. 23] and the desired trajectories of the outputs [PA eq. 19], all functions
// of the phase variable x_c: x_s^d, y_s^d linear, z_s^d the quadratic [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30], z_c^d = z0.
#include <array>
#include <string>

#include "pivot/controller/gait_parameters.hpp"
#include "pivot/controller/lip.hpp"

namespace pivot {

// Values latched at the start of the step (just after impact), stance frame.
struct StepStart {
  double xc_plus = -0.18;  // x_c+ [m]
  double xs_plus = -0.39;  // swing foot at the start of the step [m]
  double ys_plus = 0.21;
  double zs_plus = 0;    // swing foot height above the stance foot at the start of the step [m]
  double zc_plus = 0.7;  // COM height above the stance foot at the start of the step [m]
  double t_start = 0;    // time of the step's first sample [s] (the samples' clock; the ALIP step clock)
};

// Current state used by the planner, stance frame, momenta per unit mass.
template <class S>
struct PlannerStateT {
  S xc = S(0), yc = S(0);  // [m]
  S lx = S(0), ly = S(0);  // L_x/m, L_y/m [m^2/s]
  double t = 0;            // time of the sample [s] (the clock of StepStart::t_start)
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
  PhasePolynomial<4, S> xs_d;  // x_s^d(x_c): linear, or the smooth step of GaitParameters::swing_profile
  PhasePolynomial<4, S> ys_d;  // y_s^d(x_c)
  PhasePolynomial<3, S> zs_d;  // z_s^d(x_c), [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30]
  PhasePolynomial<4, S> zc_d;  // z_c^d(x_c): z0, or from z_c+ to z0 (GaitParameters::late_touchdown.com_from_start)
  S x_end = S(0);              // x_c where the swing trajectories reach the ground (their span's end) [m]
  double swing_reach = 0;      // late touchdown (gait_parameters.hpp): past x_end, see desired_outputs; 0: off
  double descent_slope = 0;    // late touchdown: -dz_s^d/dx_c past x_end, at least [m/m]
};
using GaitPlan = GaitPlanT<double>;

// A desired output at x_c and its first two derivatives in x_c.
template <class S>
struct PhaseValue {
  S v = S(0), d1 = S(0), d2 = S(0);
};

// The desired outputs H = (x_s^d, y_s^d, z_s^d, z_c^d) at x_c [PA eq. 19] [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30]:
// the plan's polynomials, and past x_end with swing_reach w > 0 (the foot not down where the plan put
// the ground; d = x_c - x_end): x_s^d and y_s^d come to rest within w, as v(x_end) + k (d - d^3 / (3 w^2))
// with k their slope at x_end, then held (C1 at both ends); z_c^d goes on along its tangent at x_end,
// and z_s^d too, its slope steepened to -descent_slope within w / 2 (a parabola, then a line: C1), so
// the swing foot keeps going down, at least as fast as descent_slope times the COM's speed.
template <class S>
std::array<PhaseValue<S>, 4> desired_outputs(const GaitPlanT<S>& plan, const S& xc) {
  std::array<PhaseValue<S>, 4> h;
  const bool late = plan.swing_reach > 0 && value_of(xc) > value_of(plan.x_end);
  const S x = late ? plan.x_end : xc;
  const auto poly = [&](const auto& p) { return PhaseValue<S>{p.value(x), p.d1(x), p.d2(x)}; };
  h = {poly(plan.xs_d), poly(plan.ys_d), poly(plan.zs_d), poly(plan.zc_d)};
  if (!late) return h;
  const S d = xc - plan.x_end;
  const double w = plan.swing_reach;
  for (int i = 0; i < 2; ++i) {  // come to rest
    const S k = h[i].d1;
    if (value_of(d) < w) {
      h[i] = {h[i].v + k * (d - d * d * d / S(3 * w * w)), k * (S(1) - d * d / S(w * w)), S(-2) * k * d / S(w * w)};
    } else {
      h[i] = {h[i].v + k * S(2.0 / 3.0 * w), S(0), S(0)};
    }
  }
  h[3] = {h[3].v + h[3].d1 * d, h[3].d1, S(0)};  // along the tangent
  const S s1 = h[2].d1, s2 = S(-plan.descent_slope);
  if (value_of(s1) <= value_of(s2)) {
    h[2] = {h[2].v + s1 * d, s1, S(0)};
  } else {
    const S dstar = S(0.5 * w), kappa = (s1 - s2) / dstar;  // the slope from s1 to s2 over w / 2
    if (value_of(d) < 0.5 * w)
      h[2] = {h[2].v + s1 * d - S(0.5) * kappa * d * d, s1 - kappa * d, -kappa};
    else
      h[2] = {h[2].v + s1 * dstar - S(0.5) * kappa * dstar * dstar + s2 * (d - dstar), s2, S(0)};
  }
  return h;
}

template <class S>
GaitPlanT<S> plan_step(const GaitParameters& p, double gravity, const StepStart& start, const PlannerStateT<S>& s);

}  // namespace pivot

#include "pivot/controller/gait_planner_impl.hpp"
