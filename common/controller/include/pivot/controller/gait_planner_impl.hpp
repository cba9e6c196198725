#pragma once
// Implementation of plan_step (templated on the scalar; included by gait_planner.hpp).
#include <algorithm>
#include <cmath>

namespace pivot {

template <class S>
GaitPlanT<S> plan_step(const GaitParameters& p, double gravity, const StepStart& start, const PlannerStateT<S>& s) {
  GaitPlanT<S> plan;
  const Lip lip{p.z0, gravity};
  plan.xc_plus = start.xc_plus;
  // [PA eq. 25]; if the LIP cannot reach Ly_minus ahead of the pivot (too little momentum), aim at
  // the pivot's far side symmetric to where we are, which keeps the trajectories defined.
  S xL = x_at_momentum<S>(lip, s.xc, s.ly, p.Ly_minus);
  if (!std::isfinite(value_of(xL))) {
    plan.reason = "L_y/m cannot reach Ly_minus on the LIP";
    xL = std::abs(value_of(s.xc)) > 0.05 ? (value_of(s.xc) > 0 ? s.xc : S(-s.xc)) : S(0.05);
  }
  S T = time_to_impact<S>(lip, s.xc, s.ly, xL, p.Ly_minus);  // [PA eq. 24]
  if (!std::isfinite(value_of(T)) || value_of(T) < 0) {
    if (plan.reason.empty()) plan.reason = "no finite time to impact";
    T = S(0);
  }
  plan.xL_minus = xL;
  plan.T = T;
  // Lateral plane at the predicted impact time.
  const LateralLipT<S> lat = LateralLipT<S>::from(lip, s.yc, s.lx);
  plan.yL_minus = lat.y(lip, T);
  plan.lx_minus = lat.lx(lip, T);
  // Pre-impact targets. [PA eq. 20]: x_s- = x_c- - x*. [PA eq. 23]: z_c_dot- = (Ly* - Ly-) / (x_c- - x*).
  plan.xs_target = xL - S(p.x_star);
  plan.zc_dot_target = S(p.Ly_star - p.Ly_minus) / (xL - S(p.x_star));
  if (p.lateral_law == LateralLaw::Paper) {
    // [PA eq. 34] with the sign that widens the step as |L_x-| grows (docs/controller.md), and
    // [PA eq. 21] in the mirrored stance frame: the next step's y_c+ (its own frame) = -(y_c- - y_s-),
    // so y_s- = y_c- + y_c*.
    plan.yc_star = S(p.yc_d) + S(p.rho) * (plan.lx_minus * plan.lx_minus - S(p.Lx_d * p.Lx_d));
  } else if (p.lateral_law == LateralLaw::PaperAsPrinted) {
    // [PA eq. 34] as printed: y_c* = y_c^d - rho ((L_x-)^2 - (L_x^d)^2).
    plan.yc_star = S(p.yc_d) - S(p.rho) * (plan.lx_minus * plan.lx_minus - S(p.Lx_d * p.Lx_d));
  } else {
    // LIP capture with width regulation (docs/controller.md). In the next step's frame,
    // y+ = y_s - y_c- (17) and l_x+ = -(l_x- - y_s z_dot-) [PA eq. 18], so C = l_x+ - z_dot- y+ =
    // -l_x- + z_dot- y_c- is fixed at impact. A symmetric lateral LIP orbit of the nominal step
    // time T_n has l_x+ = kappa y+, kappa = lambda z0 tanh(lambda T_n / 2); we ask for
    // l_x+ - kappa y+ = -gain (yc_d - y+), i.e. y+ = (C + gain yc_d) / (kappa - z_dot- + gain).
    const double xn = x_at_momentum<double>(lip, p.x_star, p.Ly_star, p.Ly_minus);
    const double Tn = time_to_impact<double>(lip, p.x_star, p.Ly_star, xn, p.Ly_minus);
    const double kappa = lip.lambda() * p.z0 * std::tanh(0.5 * lip.lambda() * Tn);
    const S C = -plan.lx_minus + plan.zc_dot_target * plan.yL_minus;
    plan.yc_star = (C + S(p.lateral_gain * p.yc_d)) / (S(kappa + p.lateral_gain) - plan.zc_dot_target);
  }
  plan.ys_target = plan.yL_minus + plan.yc_star;
  // Desired trajectories in x_c from the step's start to the predicted impact.
  const double x0 = start.xc_plus;
  S span = xL - S(x0);
  if (value_of(span) < 0.02) {
    if (plan.reason.empty()) plan.reason = "predicted impact too close to the step start";
    span = S(0.02);
  }
  plan.xs_d.k[0] = (plan.xs_target - S(start.xs_plus)) / span;
  plan.xs_d.k[1] = S(start.xs_plus) - plan.xs_d.k[0] * S(x0);
  plan.ys_d.k[0] = (plan.ys_target - S(start.ys_plus)) / span;
  plan.ys_d.k[1] = S(start.ys_plus) - plan.ys_d.k[0] * S(x0);
  // [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30]: zero at x0 and x0 + span, apex zs_max at the midpoint.
  const S x1 = S(x0) + span, a = S(-4 * p.zs_max) / (span * span);
  plan.zs_d.k[0] = a;
  plan.zs_d.k[1] = -a * (S(x0) + x1);
  plan.zs_d.k[2] = a * S(x0) * x1;
  plan.zc_d.k[3] = S(p.z0);
  plan.valid = plan.reason.empty();
  return plan;
}

}  // namespace pivot
