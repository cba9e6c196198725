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
}

template GaitPlanT<double> plan_step<double>(const GaitParameters&, double, const StepStart&, const PlannerStateT<double>&);

}  // namespace pivot
