#pragma once
// The angular-momentum variant of the Linear Inverted Pendulum (Sec. III-A, eqs. 7-11) and its
// forward-horizon predictions (Sec. IV-B, eqs. 24-26). Momenta are per unit mass (m^2/s):
// l_y = L_y/m, l_x = L_x/m, with the LIP relations l_y = z0 x_dot and l_x = -z0 y_dot that
// follow from eq. (1) at constant height (docs/controller.md derives the lateral signs).
#include <cmath>

namespace pivot {

struct Lip {
  double z0 = 0.7;
  double g = 9.81;
  double lambda() const { return std::sqrt(g / z0); }  // eq. (8)
  double sqrt_gz0() const { return std::sqrt(g * z0); }
};

// Sagittal LIP x(t) = c1 e^{lt} + c2 e^{-lt} with coefficients from (x_c, l_y), eqs. (9)-(10).
struct SagittalLip {
  double c1 = 0, c2 = 0;
  static SagittalLip from(const Lip& lip, double x, double ly) {
    SagittalLip s;
    s.c2 = 0.5 * x - ly / (2 * lip.lambda() * lip.z0);  // (9)
    s.c1 = x - s.c2;                                    // (10)
    return s;
  }
  double x(const Lip& lip, double t) const { return c1 * std::exp(lip.lambda() * t) + c2 * std::exp(-lip.lambda() * t); }  // (8)
  double ly(const Lip& lip, double t) const {  // (11)
    const double l = lip.lambda();
    return lip.z0 * l * (c1 * std::exp(l * t) - c2 * std::exp(-l * t));
  }
};

// Lateral LIP y(t) with l_x = -z0 y_dot:
//   y(t) = (y/2 - l_x/(2 lambda z0)) e^{lt} + (y/2 + l_x/(2 lambda z0)) e^{-lt}
// (eq. (26) with the signs of the l_x terms corrected for l_x = -z0 y_dot).
struct LateralLip {
  double a = 0, b = 0;  // y(t) = a e^{lt} + b e^{-lt}
  static LateralLip from(const Lip& lip, double y, double lx) {
    LateralLip s;
    s.a = 0.5 * y - lx / (2 * lip.lambda() * lip.z0);
    s.b = 0.5 * y + lx / (2 * lip.lambda() * lip.z0);
    return s;
  }
  double y(const Lip& lip, double t) const { return a * std::exp(lip.lambda() * t) + b * std::exp(-lip.lambda() * t); }
  double lx(const Lip& lip, double t) const {
    const double l = lip.lambda();
    return -lip.z0 * l * (a * std::exp(l * t) - b * std::exp(-l * t));
  }
};

// Eq. (25): the COM position at which the LIP reaches momentum ly_minus (orbital energy
// l_y^2/(g z0) - x^2 is conserved). NaN if the LIP never reaches it ahead of the pivot.
inline double x_at_momentum(const Lip& lip, double x, double ly, double ly_minus) {
  const double gz0 = lip.g * lip.z0;
  const double r = (ly_minus * ly_minus - ly * ly) / gz0 + x * x;
  return r >= 0 ? std::sqrt(r) : std::nan("");
}

// Eq. (24): time for the LIP at (x, l_y) to reach (x_minus, ly_minus). NaN if unreachable.
inline double time_to_impact(const Lip& lip, double x, double ly, double x_minus, double ly_minus) {
  const double num = x_minus * lip.sqrt_gz0() - ly_minus;
  const double den = x * lip.sqrt_gz0() - ly;
  const double ratio = num / den;
  return ratio > 0 ? -std::log(ratio) / lip.lambda() : std::nan("");
}

}  // namespace pivot
