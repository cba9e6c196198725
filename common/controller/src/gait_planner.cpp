#include "pivot/controller/gait_planner.hpp"

#include <cmath>

namespace pivot {

void GaitParameters::validate() const {
  auto check = [](bool ok, const char* name, double v) {
    if (!ok || !std::isfinite(v))
      throw std::invalid_argument(std::string("gait parameter '") + name + "' out of range: " + std::to_string(v));
  };
  check(z0 > 0.3 && z0 < 1.0, "z0", z0);
  check(x_star < 0 && x_star > -0.5, "x_star", x_star);
  check(yc_d > 0 && yc_d < 0.4, "yc_d", yc_d);
  // Upper bounds: L_y/m = z0 v on the LIP ([PA eq. 1]); 2.5 m^2/s is 2.8 m/s at z0 = 0.9 m, twice
  // the robot's walking range. A number beyond them is a typo or an attack, never a gait.
  check(Ly_star > 0 && Ly_star <= 2.5, "Ly_star", Ly_star);
  check(Ly_minus > 0 && Ly_minus <= 2.5, "Ly_minus", Ly_minus);
  check(Lx_d >= 0 && Lx_d <= 1.0, "Lx_d", Lx_d);
  check(rho >= 0 && rho <= 10, "rho", rho);
  check(zs_max > 0 && zs_max < 0.3, "zs_max", zs_max);
  check(u_max > 0 && u_max <= 1000, "u_max", u_max);
  check(lateral_gain >= 0 && lateral_gain <= 5, "lateral_gain", lateral_gain);
  const StepAdaptation& a = adaptation;
  check(a.impact_window >= 0 && a.impact_window <= 0.2, "step_adaptation.impact_window", a.impact_window);
  check(a.zc_dot_min >= -2 && a.zc_dot_min <= 0, "step_adaptation.zc_dot_min", a.zc_dot_min);
  check(a.zc_dot_max >= 0 && a.zc_dot_max <= 2, "step_adaptation.zc_dot_max", a.zc_dot_max);
  check(a.xc_plus_min > -0.6 && a.xc_plus_min <= x_star, "step_adaptation.xc_plus_min", a.xc_plus_min);
  check(a.xc_plus_max >= x_star && a.xc_plus_max < 0, "step_adaptation.xc_plus_max", a.xc_plus_max);
  check(a.min_step_advance >= 0 && a.min_step_advance <= 0.5, "step_adaptation.min_step_advance", a.min_step_advance);
  check(a.min_step_time >= 0 && a.min_step_time <= 1.0, "step_adaptation.min_step_time", a.min_step_time);
  check(a.low_energy_margin >= 0 && a.low_energy_margin < 1, "step_adaptation.low_energy_margin", a.low_energy_margin);
  check(a.catch_offset >= 0 && a.catch_offset <= 0.2, "step_adaptation.catch_offset", a.catch_offset);
  check(a.catch_min_advance >= 0.01 && a.catch_min_advance <= 0.3, "step_adaptation.catch_min_advance", a.catch_min_advance);
  check(a.due_overshoot >= 0 && a.due_overshoot <= 0.1, "step_adaptation.due_overshoot", a.due_overshoot);
  check(a.step_width_max > 0 && a.step_width_max <= 0.8, "step_adaptation.step_width_max", a.step_width_max);
  check(a.step_cross_max >= 0 && a.step_cross_max <= 0.8, "step_adaptation.step_cross_max", a.step_cross_max);
  check(alip.step_time == 0 || (alip.step_time >= 0.15 && alip.step_time <= 1.5), "alip_footstep.step_time", alip.step_time);
  check(alip.xc_plus_min > -0.6 && alip.xc_plus_min < alip.xc_plus_max, "alip_footstep.xc_plus_min", alip.xc_plus_min);
  check(alip.xc_plus_max < 0, "alip_footstep.xc_plus_max", alip.xc_plus_max);
  check(alip.step_width_max > 0 && alip.step_width_max <= 0.8, "alip_footstep.step_width_max", alip.step_width_max);
  check(alip.impact_window >= 0 && alip.impact_window <= 0.2, "alip_footstep.impact_window", alip.impact_window);
  check(alip.due_overshoot >= 0 && alip.due_overshoot <= 0.1, "alip_footstep.due_overshoot", alip.due_overshoot);
  if (alip.enabled && adaptation.enabled)
    throw std::invalid_argument("gait parameters: alip_footstep and step_adaptation are two step planners; enable one");
  check(late_touchdown.swing_reach > 0 && late_touchdown.swing_reach <= 0.3, "late_touchdown.swing_reach", late_touchdown.swing_reach);
  check(late_touchdown.descent_slope >= 0 && late_touchdown.descent_slope <= 10, "late_touchdown.descent_slope",
        late_touchdown.descent_slope);
}

void GaitParameters::validate_orbit(double gravity) const {
  const Lip lip{z0, gravity};
  const double energy = Ly_star * Ly_star - gravity * z0 * x_star * x_star;
  if (!(energy > 0))
    throw std::invalid_argument("gait parameter 'Ly_star' out of range: " + std::to_string(Ly_star) +
                                " m^2/s does not carry the LIP from x_star over the pivot (at least " +
                                std::to_string(std::sqrt(gravity * z0) * std::abs(x_star)) + ")");
  const double xn = x_at_momentum<double>(lip, x_star, Ly_star, Ly_minus);
  const double Tn = std::isfinite(xn) ? time_to_impact<double>(lip, x_star, Ly_star, xn, Ly_minus) : xn;
  if (!(Ly_minus * Ly_minus > energy) || !std::isfinite(Tn) || !(Tn > 0))
    throw std::invalid_argument("gait parameter 'Ly_minus' out of range: " + std::to_string(Ly_minus) +
                                " m^2/s is never reached ahead of the pivot from (x_star, Ly_star) (above " +
                                std::to_string(std::sqrt(energy)) + ")");
}

template GaitPlanT<double> plan_step<double>(const GaitParameters&, double, const StepStart&, const PlannerStateT<double>&);

}  // namespace pivot
