#include "pivot/controller/gait_speed.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "pivot/controller/lip.hpp"

namespace pivot {

double lip_speed(const GaitParameters& g, double gravity) {
  const Lip lip{g.z0, gravity};
  const double xL = x_at_momentum<double>(lip, g.x_star, g.Ly_star, g.Ly_minus);
  const double T = time_to_impact<double>(lip, g.x_star, g.Ly_star, xL, g.Ly_minus);
  if (!std::isfinite(xL) || !std::isfinite(T) || T <= 0) return std::numeric_limits<double>::quiet_NaN();
  return (xL - g.x_star) / T;
}

GaitParameters with_lip_speed(GaitParameters g, double speed, double gravity) {
  auto at = [&](double k) {
    GaitParameters s = g;
    s.Ly_star *= k;
    s.Ly_minus *= k;
    return s;
  };
  // The speed grows with the factor (more momentum, same positions). Below some factor the LIP
  // from (x*, L_y*) has too little energy to pass over the pivot (no speed): start above it.
  double lo = 0.1, hi = 4.0;
  while (lo < hi && !std::isfinite(lip_speed(at(lo), gravity))) lo += 0.005;
  const double v_lo = lip_speed(at(lo), gravity), v_hi = lip_speed(at(hi), gravity);
  if (!(speed > 0) || !std::isfinite(v_lo) || !std::isfinite(v_hi) || speed < v_lo || speed > v_hi)
    throw std::invalid_argument("speed " + std::to_string(speed) + " m/s is outside what scaling L_y* and L_y- gives (" +
                                std::to_string(v_lo) + " to " + std::to_string(v_hi) + " m/s)");
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (lip_speed(at(mid), gravity) < speed ? lo : hi) = mid;
  }
  return at(0.5 * (lo + hi));
}

}  // namespace pivot
