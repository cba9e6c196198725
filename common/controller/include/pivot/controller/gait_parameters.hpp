#pragma once
// Gait parameters of Sec. V-A (deploy/config/controller.yaml). Momenta per unit mass (m^2/s).
#include <stdexcept>
#include <string>

namespace pivot {

// Lateral foot placement: the paper's [PA eq. 34] sign-corrected (Paper) or as printed
// (PaperAsPrinted: narrows the step as |L_x-| grows; diverges, docs/controller.md), or LIP
// capture onto a symmetric lateral orbit.
enum class LateralLaw { Paper, PaperAsPrinted, Capture };

struct GaitParameters {
  double z0 = 0.7;         // nominal COM height [m]
  double x_star = -0.18;   // desired post-impact x_c [m]
  double yc_d = 0.12;      // lateral reference y_c^d of [PA eq. 34] [m]
  double Ly_star = 0.7;    // desired post-impact L_y/m [m^2/s]
  double Ly_minus = 0.75;  // pre-impact L_y/m at which the swing foot strikes [m^2/s]
  double Lx_d = 0.26;      // lateral momentum reference L_x^d/m of [PA eq. 34] [m^2/s]
  double rho = 0.75;       // gain of [PA eq. 34] [s^2/m^3]
  double zs_max = 0.05;    // swing foot apex height of [PA eq. 30] [m]
  double u_max = 250;      // torque limit [N m]
  LateralLaw lateral_law = LateralLaw::Paper;
  double lateral_gain = 0.5;  // width regulation of the capture law [m/s]
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

}  // namespace pivot
