#include "pivot/controller/gait_planner.hpp"

#include <cmath>

namespace pivot {

void GaitParameters::validate() const {
  auto check = [](bool ok, const char* name, double v) {
    if (!ok || !std::isfinite(v)) throw std::invalid_argument(std::string("gait parameter '") + name + "' out of range: " + std::to_string(v));
  };
  check(z0 > 0.3 && z0 < 1.0, "z0", z0);
  check(x_star < 0 && x_star > -0.5, "x_star", x_star);
  check(yc_d > 0 && yc_d < 0.4, "yc_d", yc_d);
  check(Ly_star > 0, "Ly_star", Ly_star);
  check(Ly_minus > 0, "Ly_minus", Ly_minus);
  check(Lx_d >= 0, "Lx_d", Lx_d);
  check(rho >= 0, "rho", rho);
  check(zs_max > 0 && zs_max < 0.3, "zs_max", zs_max);
  check(u_max > 0, "u_max", u_max);
}

GaitPlan plan_step(const GaitParameters& p, double gravity, const StepStart& start, const PlannerState& s) {
  GaitPlan plan;
  const Lip lip{p.z0, gravity};
  plan.xc_plus = start.xc_plus;
  // Eq. (25); if the LIP cannot reach Ly_minus ahead of the pivot (too little momentum), aim at
  // the pivot's far side symmetric to where we are, which keeps the trajectories defined.
  double xL = x_at_momentum(lip, s.xc, s.ly, p.Ly_minus);
  if (!std::isfinite(xL)) {
    plan.reason = "L_y/m cannot reach Ly_minus on the LIP";
    xL = std::max(std::abs(s.xc), 0.05);
  }
  double T = time_to_impact(lip, s.xc, s.ly, xL, p.Ly_minus);  // (24)
  if (!std::isfinite(T) || T < 0) {
    if (plan.reason.empty()) plan.reason = "no finite time to impact";
    T = 0;
  }
  plan.xL_minus = xL;
  plan.T = T;
  // Lateral plane at the predicted impact time.
  const LateralLip lat = LateralLip::from(lip, s.yc, s.lx);
  plan.yL_minus = lat.y(lip, T);
  plan.lx_minus = lat.lx(lip, T);
  // Eq. (34) with the sign that widens the step as |L_x-| grows (docs/controller.md).
  plan.yc_star = p.yc_d + p.rho * (plan.lx_minus * plan.lx_minus - p.Lx_d * p.Lx_d);
  // Pre-impact targets. (20): x_s- = x_c- - x*. (21) in the mirrored stance frame: the next
  // step's y_c+ (its own frame) = -(y_c- - y_s-), so y_s- = y_c- + y_c*.
  plan.xs_target = xL - p.x_star;
  plan.ys_target = plan.yL_minus + plan.yc_star;
  if (p.lateral_law == LateralLaw::Capture) {
    // LIP capture with width regulation (docs/controller.md). In the next step's frame,
    // y+ = y_s - y_c- (17) and l_x+ = -(l_x- - y_s z_dot-) (18), so C = l_x+ - z_dot- y+ =
    // -l_x- + z_dot- y_c- is fixed at impact. A symmetric lateral LIP orbit of the nominal step
    // time T_n has l_x+ = kappa y+, kappa = lambda z0 tanh(lambda T_n / 2); we ask for
    // l_x+ - kappa y+ = -gain (yc_d - y+), i.e. y+ = (C + gain yc_d) / (kappa - z_dot- + gain).
    const double xn = x_at_momentum(lip, p.x_star, p.Ly_star, p.Ly_minus);
    const double Tn = time_to_impact(lip, p.x_star, p.Ly_star, xn, p.Ly_minus);
    const double kappa = lip.lambda() * p.z0 * std::tanh(0.5 * lip.lambda() * Tn);
    const double zd = (p.Ly_star - p.Ly_minus) / (xL - p.x_star);
    const double C = -plan.lx_minus + zd * plan.yL_minus;
    plan.yc_star = (C + p.lateral_gain * p.yc_d) / (kappa - zd + p.lateral_gain);
    plan.ys_target = plan.yc_star + plan.yL_minus;
  }
  plan.zc_dot_target = (p.Ly_star - p.Ly_minus) / (xL - p.x_star);  // (23)
  // Desired trajectories in x_c from the step's start to the predicted impact.
  const double x0 = start.xc_plus;
  double span = xL - x0;
  if (span < 0.02) {
    if (plan.reason.empty()) plan.reason = "predicted impact too close to the step start";
    span = 0.02;
  }
  plan.xs_d.k[0] = (plan.xs_target - start.xs_plus) / span;
  plan.xs_d.k[1] = start.xs_plus - plan.xs_d.k[0] * x0;
  plan.ys_d.k[0] = (plan.ys_target - start.ys_plus) / span;
  plan.ys_d.k[1] = start.ys_plus - plan.ys_d.k[0] * x0;
  // (27)-(30): zero at x0 and x0 + span, apex zs_max at the midpoint.
  const double x1 = x0 + span, a = -4 * p.zs_max / (span * span);
  plan.zs_d.k[0] = a;
  plan.zs_d.k[1] = -a * (x0 + x1);
  plan.zs_d.k[2] = a * x0 * x1;
  plan.zc_d.k[3] = p.z0;
  plan.valid = plan.reason.empty();
  return plan;
}

}  // namespace pivot
