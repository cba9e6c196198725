#pragma once
// The angular-momentum variant of the Linear Inverted Pendulum (Sec. III-A, [PA eq. 7] [PA eq. 8] [PA eq. 9] [PA eq. 10] [PA eq. 11]) and its
// forward-horizon predictions (Sec. IV-B, [PA eq. 24] [PA eq. 25] [PA eq. 26]). Momenta are per unit mass (m^2/s):
// l_y = L_y/m, l_x = L_x/m, with the LIP relations l_y = z0 x_dot and l_x = -z0 y_dot that
// follow from [PA eq. 1] at constant height (docs/controller.md derives the lateral signs).
// Templated on the scalar so the planner can be differentiated (exact Lie derivatives).
#include <cmath>
#include <limits>

namespace pivot {

// Plain value of a (possibly nested AutoDiff) scalar.
inline double value_of(double x) { return x; }
template <class S>
double value_of(const S& x) {
  return value_of(x.value());
}

struct Lip {
  double z0 = 0.7;
  double g = 9.81;
  double lambda() const { return std::sqrt(g / z0); }  // [PA eq. 8]
  double sqrt_gz0() const { return std::sqrt(g * z0); }
};

// Sagittal LIP x(t) = c1 e^{lt} + c2 e^{-lt} with coefficients from (x_c, l_y), [PA eq. 9] [PA eq. 10].
template <class S>
struct SagittalLipT {
  S c1 = S(0), c2 = S(0);
  static SagittalLipT from(const Lip& lip, const S& x, const S& ly) {
    SagittalLipT s;
    s.c2 = S(0.5) * x - ly / S(2 * lip.lambda() * lip.z0);  // [PA eq. 9]
    s.c1 = x - s.c2;                                        // [PA eq. 10]
    return s;
  }
  S x(const Lip& lip, const S& t) const {  // [PA eq. 8]
    using std::exp;
    return c1 * exp(S(lip.lambda()) * t) + c2 * exp(S(-lip.lambda()) * t);
  }
  S ly(const Lip& lip, const S& t) const {  // [PA eq. 11]
    using std::exp;
    const double l = lip.lambda();
    return S(lip.z0 * l) * (c1 * exp(S(l) * t) - c2 * exp(S(-l) * t));
  }
};
using SagittalLip = SagittalLipT<double>;

// Lateral LIP y(t) with l_x = -z0 y_dot:
//   y(t) = (y/2 - l_x/(2 lambda z0)) e^{lt} + (y/2 + l_x/(2 lambda z0)) e^{-lt}
// ([PA eq. 26] with the signs of the l_x terms corrected for l_x = -z0 y_dot).
template <class S>
struct LateralLipT {
  S a = S(0), b = S(0);  // y(t) = a e^{lt} + b e^{-lt}
  static LateralLipT from(const Lip& lip, const S& y, const S& lx) {
    LateralLipT s;
    s.a = S(0.5) * y - lx / S(2 * lip.lambda() * lip.z0);
    s.b = S(0.5) * y + lx / S(2 * lip.lambda() * lip.z0);
    return s;
  }
  S y(const Lip& lip, const S& t) const {
    using std::exp;
    return a * exp(S(lip.lambda()) * t) + b * exp(S(-lip.lambda()) * t);
  }
  S lx(const Lip& lip, const S& t) const {
    using std::exp;
    const double l = lip.lambda();
    return S(-lip.z0 * l) * (a * exp(S(l) * t) - b * exp(S(-l) * t));
  }
};
using LateralLip = LateralLipT<double>;

// [PA eq. 25]: the COM position at which the LIP reaches momentum ly_minus (orbital energy
// l_y^2/(g z0) - x^2 is conserved). NaN if the LIP never reaches it ahead of the pivot.
template <class S>
S x_at_momentum(const Lip& lip, const S& x, const S& ly, double ly_minus) {
  using std::sqrt;
  const double gz0 = lip.g * lip.z0;
  const S r = (S(ly_minus * ly_minus) - ly * ly) / S(gz0) + x * x;
  return value_of(r) >= 0 ? S(sqrt(r)) : S(std::numeric_limits<double>::quiet_NaN());
}

// [PA eq. 24]: time for the LIP at (x, l_y) to reach (x_minus, ly_minus). NaN if unreachable.
template <class S>
S time_to_impact(const Lip& lip, const S& x, const S& ly, const S& x_minus, double ly_minus) {
  using std::log;
  const S num = x_minus * S(lip.sqrt_gz0()) - S(ly_minus);
  const S den = x * S(lip.sqrt_gz0()) - ly;
  const S ratio = num / den;
  return value_of(ratio) > 0 ? S(-log(ratio) / S(lip.lambda())) : S(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace pivot
