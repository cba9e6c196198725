#pragma once
// Gait parameters of Sec. V-A (deploy/config/controller.yaml). Momenta per unit mass (m^2/s).
#include <stdexcept>
#include <string>

namespace pivot {

// Lateral foot placement: the paper's [PA eq. 34] sign-corrected (Paper) or as printed
// (PaperAsPrinted: narrows the step as |L_x-| grows; diverges, docs/controller.md), or LIP
// capture onto a symmetric lateral orbit.
enum class LateralLaw { Paper, PaperAsPrinted, Capture };

// The swing foot's horizontal trajectories x_s^d, y_s^d in x_c from the step's start to the
// touchdown: Linear as [PA eq. 19] has them (the foot lands moving at the slope times the COM's
// speed, about 2 m/s forward on the nominal orbit), or Smooth: the smooth step
// 3 s^2 - 2 s^3 of s = (x_c - x_c+) / span, leaving and reaching the ground at rest in the
// stance frame (a foot on real ground that lands moving slides), or Landing: s + s^2 - s^3,
// leaving as the linear one does and landing at rest, or Lift: 2 s^2 - s^3, leaving at rest (the
// trailing foot stood on the ground) and landing as the linear one does.
enum class SwingProfile { Linear, Smooth, Landing, Lift };

// Step adaptation from the momentum LIP (docs/controller.md "Step adaptation"); off is the paper's
// L_y trigger [PA eq. 24] [PA eq. 25] with x_c+ = x* [PA eq. 20]. On, the nominal orbit is unchanged
// (every bound below holds on it) and, off it:
//   * the impact is kept within `impact_window` of the nominal orbit's pre-impact x_c;
//   * the step ends early when the lateral placement needed at the impact would be wider than
//     step_width_max (a long step lets the lateral LIP diverge);
//   * x_c+ is placed so that the post-impact state has the nominal orbit's energy, with the
//     pre-impact z_c_dot of [PA eq. 16] bounded to what the torques can give.
struct StepAdaptation {
  bool enabled = false;
  double impact_window = 0.03;                      // |x_c- - nominal x_c-| bound [m]
  double zc_dot_min = -1.0, zc_dot_max = 0.1;       // pre-impact z_c_dot range [m/s]
  double xc_plus_min = -0.32, xc_plus_max = -0.06;  // post-impact x_c range [m]
  double step_width_max = 0.34;                     // a wider y_s- ends the step early [m]
  double step_cross_max = 0;                        // so does a crossing step's y_s- < -this [m] (0: off)
  bool land_on_bound = false;                       // a step a bound ends lands on it (its y_s- held there)
  double min_step_advance = 0.2;                    // x_c- - x_c+ of a step the width bound ends, at least [m],
  double min_step_time = 0;                         // or this long after its start if that comes sooner, and
                                                    // older than this, at once [s] (0: off)
  // Below the nominal energy after the impact, x_c+ = -low_energy_margin l_y+ / sqrt(g z0): the COM
  // passes over the next foot with (1 - margin^2) of its kinetic share left (0: xc_plus_max).
  double low_energy_margin = 0;
  // A step behind: when the LIP turns the COM back short of the impact window (pushed back), the
  // step is due now and its foot lands catch_offset behind the COM (further if the COM moves back),
  // once x_c has advanced catch_min_advance from x_c+ (catch_offset 0: off, the paper's impact).
  double catch_offset = 0;          // [m]
  double catch_min_advance = 0.03;  // [m]
  double due_overshoot = 0.02;      // a due step's swing ends this far behind x_c [m]
  // A step ended early and due now: x_s^d, y_s^d its targets as they move, x_s^d = x_c - x_c+
  // (slope 1 in x_c, as x_s- = x_c- - x_c+ with x_c- = x_c) and y_s^d = y_s- (flat). Off, the
  // lines of [PA eq. 19] re-planned every tick to end just behind x_c: their slope asks the foot
  // for ~3 m/s forward while its target moves at x_c_dot (docs/controller.md "Step adaptation").
  bool due_on_target = false;
  // [PA eq. 16] has level feet. A foot landing h higher takes m h x_c_dot- of the momentum about
  // it (l_y+ = l_y- + z_c_dot- (x_c- - x_c+) - h x_c_dot-, x_c_dot- ~ l_y- / z0): the next foot is
  // expected rise_gain times as far above this one as this one is above the trailing foot
  // (place_step). 0: level feet, the paper's.
  double rise_gain = 0;
};

// Late touchdown (docs/controller.md "Blind walking"): the swing foot not on the ground where the
// plan ends its trajectories (x_end: a step down, a downhill slope the controller is not told of).
// The paper's polynomials would go on: x_s^d reaching ever further forward until the leg is
// straight, z_c^d and z_s^d on their curves. On, the swing foot comes to rest horizontally within
// swing_reach of x_c past x_end and keeps going down at the rate it was landing with, and the COM
// height follows its tangent (gait_planner.hpp, desired_outputs). Off is the paper's.
struct LateTouchdown {
  bool enabled = false;
  double swing_reach = 0.05;   // x_c past x_end within which the swing foot stops reaching forward [m]
  double descent_slope = 1.5;  // the swing foot goes down at least this fast per unit of x_c [m/m]
  // z_s^d starts at the swing foot's height at the step's start when that is above the stance
  // foot (StepStart::zs_plus > 0: after a step down, on a downhill slope: the paper's z_s^d = 0
  // there presses the trailing foot into the ground it stands on) and ends at the stance foot's
  // level; a foot below the stance foot (after a step up) is lifted to that level at once, as by
  // the paper's, to clear the edge it stepped over. false: [PA eq. 27] [PA eq. 28] [PA eq. 29]
  // [PA eq. 30], from the stance foot's level. Independent of `enabled`.
  bool lift_from_foot = false;
  // When the COM starts the step below z0 (StepStart::zc_plus: after a step up, uphill), z_c^d
  // starts there and comes to z0 at x_end on 3 s^2 - 2 s^3, at rest at both ends, instead of
  // z0 at once. A COM above z0 (after a step down) is brought down at once, as by the paper's:
  // raised gradually it stood on a near-straight leg (docs/controller.md). false: z_c^d = z0, the
  // paper's. Independent of `enabled`.
  bool com_from_start = false;
};

// ALIP foot placement (docs/controller.md "ALIP baseline"), a baseline from Gong & Grizzle's
// one-step-ahead prediction of the angular momentum about the contact point, not the paper's
// controller: the step lasts step_time from its start; the angular momentum at its end, l-, is
// predicted on the LIP from the state now; the impact keeps it (z_c_dot- = 0 in [PA eq. 23]), and
// the next step's x_c+ and y_c+ are placed so that the LIP from them reaches, after step_time,
// the end-of-step momenta of the symmetric orbit: l_y = Ly_minus, and l_x of the lateral orbit of
// half-width yc_d. Enabled, it replaces both the paper's L_y trigger and step adaptation.
struct AlipFootstep {
  bool enabled = false;
  double step_time = 0;                             // [s]; 0: the nominal orbit's (x*, L_y*) to L_y-
  double xc_plus_min = -0.32, xc_plus_max = -0.06;  // post-impact x_c range [m]
  double step_width_max = 0.34;                     // y_s- at most [m]
  double due_overshoot = 0.02;                      // a step past its time: its swing ends this far behind x_c [m]
  // Step-timing adaptation: > 0, the impact comes no later than where x_c is this far past the
  // symmetric orbit's x_c- (a step pushed forward ends early); 0: off, the step lasts step_time.
  double impact_window = 0;  // [m]
};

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
  SwingProfile swing_profile = SwingProfile::Linear;
  double lateral_gain = 0.5;  // width regulation of the capture law [m/s]
  StepAdaptation adaptation;
  LateTouchdown late_touchdown;
  AlipFootstep alip;
  // Throws std::invalid_argument naming the field.
  void validate() const;
  // The nominal orbit exists under `gravity`: the LIP from (x*, L_y*) passes over the pivot
  // (orbital energy L_y*^2 - g z0 x*^2 > 0) and reaches L_y- ahead of it, at a finite time
  // [PA eq. 24] [PA eq. 25]. Without it the planners have no nominal step (time, lateral
  // orbit) and plan NaN. Throws std::invalid_argument naming Ly_star or Ly_minus.
  void validate_orbit(double gravity) const;
};

}  // namespace pivot
