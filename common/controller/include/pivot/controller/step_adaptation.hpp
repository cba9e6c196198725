#pragma once
// Step adaptation from the momentum LIP (GaitParameters::adaptation, docs/controller.md "Step
// adaptation"): when the impact happens, and where x_c+ lands, for a state off the nominal orbit.
// The paper fixes both: impact when L_y reaches L_y- [PA eq. 24] [PA eq. 25], x_c+ = x* [PA eq. 20],
// and z_c_dot- whatever [PA eq. 23] needs. Off the orbit that asks for a step that ends at once
// (pushed forward), or lasts long enough for the lateral LIP to diverge (pushed back), and for a
// z_c_dot- beyond what the torques give. Templated on the scalar, as plan_step.
#include <algorithm>
#include <cmath>
#include <limits>

#include "pivot/controller/gait_parameters.hpp"
#include "pivot/controller/lip.hpp"

namespace pivot {

template <class S>
S clamp_scalar(const S& v, double lo, double hi) {
  if (value_of(v) < lo) return S(lo);
  if (value_of(v) > hi) return S(hi);
  return v;
}

// The nominal orbit's pre-impact x_c: where the LIP from (x*, L_y*) reaches L_y- [PA eq. 25].
inline double nominal_impact_x(const GaitParameters& p, const Lip& lip) {
  return x_at_momentum<double>(lip, p.x_star, p.Ly_star, p.Ly_minus);
}

// Time for the sagittal LIP to reach x_target going forward: x(t) = c1 u + c2 / u with
// u = e^{lambda t} [PA eq. 8], the smallest root u >= 1 of c1 u^2 - x_target u + c2 = 0. NaN if none.
template <class S>
S time_to_reach(const Lip& lip, const SagittalLipT<S>& sag, const S& x_target) {
  using std::log;
  using std::sqrt;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const S disc = x_target * x_target - S(4) * sag.c1 * sag.c2;
  if (value_of(sag.c1) <= 1e-12 || value_of(disc) < 0) return S(nan);
  const S root = sqrt(disc);
  const S u_low = (x_target - root) / (S(2) * sag.c1), u_high = (x_target + root) / (S(2) * sag.c1);
  const S u = value_of(u_low) >= 1 ? u_low : u_high;
  if (value_of(u) < 1) return S(nan);
  return log(u) / S(lip.lambda());
}

// Where the next step starts for an impact at (x_c-, l_y-): [PA eq. 23] with x_c+ for x*,
// z_c_dot- = (L_y* - l_y-) / (x_c- - x_c+), within its bounds. On the nominal orbit it is within
// them, l_y+ = L_y* by [PA eq. 16] and x_c+ = x*: nothing changes. Beyond a bound z, l_y+ = a - z x_c+
// with a = l_y- + z x_c- ([PA eq. 16], [PA eq. 15]), and x_c+ is put where the next step starts on
// the nominal orbit's energy level l_y^2 - g z0 x^2 = E (conserved on the LIP): the negative root
// of (g z0 - z^2) x^2 + 2 a z x - (a^2 - E) = 0; then x_c+ within its bounds. Below that energy,
// xc_plus_max, or with low_energy_margin m the foot that the COM passes with margin.
template <class S>
struct StepPlacement {
  S xc_plus = S(0);  // post-impact x_c of the next step [m]
  S zc_dot = S(0);   // pre-impact z_c_dot [m/s]
};

template <class S>
StepPlacement<S> place_step(const GaitParameters& p, const Lip& lip, const S& x_minus, const S& ly_minus_level, double rise = 0) {
  using std::sqrt;
  const S ly_minus = ly_minus_level * S(1.0 - rise / lip.z0);
  const StepAdaptation& a = p.adaptation;
  const double gz0 = lip.g * lip.z0;
  const double energy = p.Ly_star * p.Ly_star - gz0 * p.x_star * p.x_star;
  StepPlacement<S> r;
  r.xc_plus = S(p.x_star);
  r.zc_dot = (S(p.Ly_star) - ly_minus) / (x_minus - r.xc_plus);  // [PA eq. 23]
  if (value_of(r.zc_dot) >= a.zc_dot_min && value_of(r.zc_dot) <= a.zc_dot_max) return r;
  const double z = value_of(r.zc_dot) < a.zc_dot_min ? a.zc_dot_min : a.zc_dot_max;
  const S lin = ly_minus + S(z) * x_minus;
  const S qa = S(gz0 - z * z), qb = S(2 * z) * lin, qc = S(energy) - lin * lin;
  const S disc = qb * qb - S(4) * qa * qc;
  if (value_of(qc) < 0 && value_of(disc) >= 0 && value_of(qa) > 0) {
    r.xc_plus = (-qb - sqrt(disc)) / (S(2) * qa);
  } else if (a.low_energy_margin > 0) {
    // Not even the nominal energy after the impact: the next foot where the COM passes over it with
    // margin, x_c+ = -m l_y+ / sqrt(g z0) with l_y+ = lin - z x_c+ [PA eq. 16].
    const double k = std::sqrt(gz0), m = a.low_energy_margin;
    r.xc_plus = clamp_scalar<S>(S(-m) * lin / S(k - m * z), a.xc_plus_min, -0.01);
    r.zc_dot = clamp_scalar<S>((S(p.Ly_star) - ly_minus) / (x_minus - r.xc_plus), a.zc_dot_min, a.zc_dot_max);
    return r;
  } else {
    r.xc_plus = S(a.xc_plus_max);  // not even the nominal energy after the impact: the shortest step
  }
  r.xc_plus = clamp_scalar<S>(r.xc_plus, a.xc_plus_min, a.xc_plus_max);
  r.zc_dot = clamp_scalar<S>((S(p.Ly_star) - ly_minus) / (x_minus - r.xc_plus), a.zc_dot_min, a.zc_dot_max);
  return r;
}

}  // namespace pivot
