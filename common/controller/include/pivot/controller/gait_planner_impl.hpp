#pragma once
// Implementation of plan_step (templated on the scalar; included by gait_planner.hpp).
#include <algorithm>
#include <cmath>

#include "pivot/controller/step_adaptation.hpp"

namespace pivot {
namespace detail {

template <class S>
struct LateralTarget {
  S yL_minus = S(0), lx_minus = S(0), yc_star = S(0);
  S ys() const { return yL_minus + yc_star; }  // [PA eq. 21] in the mirrored stance frame
};

// The lateral plane at an impact T from now, [PA eq. 26], and the next step's y_c+.
template <class S>
LateralTarget<S> lateral_target(const GaitParameters& p, const Lip& lip, const LateralLipT<S>& lat, const S& T, const S& zc_dot) {
  LateralTarget<S> t;
  t.yL_minus = lat.y(lip, T);
  t.lx_minus = lat.lx(lip, T);
  if (p.lateral_law == LateralLaw::Paper) {
    // [PA eq. 34] with the sign that widens the step as |L_x-| grows (docs/controller.md), and
    // [PA eq. 21] in the mirrored stance frame: the next step's y_c+ (its own frame) = -(y_c- - y_s-),
    // so y_s- = y_c- + y_c*.
    t.yc_star = S(p.yc_d) + S(p.rho) * (t.lx_minus * t.lx_minus - S(p.Lx_d * p.Lx_d));
  } else if (p.lateral_law == LateralLaw::PaperAsPrinted) {
    // [PA eq. 34] as printed: y_c* = y_c^d - rho ((L_x-)^2 - (L_x^d)^2).
    t.yc_star = S(p.yc_d) - S(p.rho) * (t.lx_minus * t.lx_minus - S(p.Lx_d * p.Lx_d));
  } else {
    // LIP capture with width regulation (docs/controller.md). In the next step's frame,
    // y+ = y_s - y_c- (17) and l_x+ = -(l_x- - y_s z_dot-) [PA eq. 18], so C = l_x+ - z_dot- y+ =
    // -l_x- + z_dot- y_c- is fixed at impact. A symmetric lateral LIP orbit of the nominal step
    // time T_n has l_x+ = kappa y+, kappa = lambda z0 tanh(lambda T_n / 2); we ask for
    // l_x+ - kappa y+ = -gain (yc_d - y+), i.e. y+ = (C + gain yc_d) / (kappa - z_dot- + gain).
    const double xn = x_at_momentum<double>(lip, p.x_star, p.Ly_star, p.Ly_minus);
    const double Tn = time_to_impact<double>(lip, p.x_star, p.Ly_star, xn, p.Ly_minus);
    const double kappa = lip.lambda() * p.z0 * std::tanh(0.5 * lip.lambda() * Tn);
    const S C = -t.lx_minus + zc_dot * t.yL_minus;
    t.yc_star = (C + S(p.lateral_gain * p.yc_d)) / (S(kappa + p.lateral_gain) - zc_dot);
  }
  return t;
}

// The impact of this step: when (T), where (x_c-), and the next step's x_c+ and z_c_dot-.
template <class S>
struct ImpactPlan {
  S T = S(0), xL = S(0), xc_plus = S(0), zc_dot = S(0);
  S x_touchdown = S(0);      // where the swing trajectories reach the ground (xL, or behind x_c when due)
  bool ended_early = false;  // due now short of the impact window: by the width or crossing bound, or a step behind
  LateralTarget<S> lateral;
};

// The paper: impact when L_y reaches L_y- [PA eq. 24] [PA eq. 25], x_c+ = x* [PA eq. 20], z_c_dot-
// from [PA eq. 23].
template <class S>
ImpactPlan<S> paper_impact(const GaitParameters& p, const Lip& lip, const PlannerStateT<S>& s, std::string& reason) {
  ImpactPlan<S> im;
  // [PA eq. 25]; if the LIP cannot reach Ly_minus ahead of the pivot (too little momentum), aim at
  // the pivot's far side symmetric to where we are, which keeps the trajectories defined.
  S xL = x_at_momentum<S>(lip, s.xc, s.ly, p.Ly_minus);
  if (!std::isfinite(value_of(xL))) {
    reason = "L_y/m cannot reach Ly_minus on the LIP";
    xL = std::abs(value_of(s.xc)) > 0.05 ? (value_of(s.xc) > 0 ? s.xc : S(-s.xc)) : S(0.05);
  }
  S T = time_to_impact<S>(lip, s.xc, s.ly, xL, p.Ly_minus);  // [PA eq. 24]
  if (!std::isfinite(value_of(T)) || value_of(T) < 0) {
    if (reason.empty()) reason = "no finite time to impact";
    T = S(0);
  }
  im.T = T;
  im.xL = xL;
  im.x_touchdown = xL;
  im.xc_plus = S(p.x_star);
  im.zc_dot = S(p.Ly_star - p.Ly_minus) / (xL - S(p.x_star));  // [PA eq. 23]
  im.lateral = lateral_target<S>(p, lip, LateralLipT<S>::from(lip, s.yc, s.lx), T, im.zc_dot);
  return im;
}

// With step adaptation (step_adaptation.hpp): the paper's impact x_c- kept within the window about
// the nominal one, the step ended early when the lateral placement would be wider than the bound
// (but not before x_c has advanced min_step_advance from the step's start, or min_step_time has
// passed: the first milliseconds after a touchdown are mid-impact, and their momenta are not the
// LIP's), and x_c+ from place_step. Where the LIP does not reach the window: a step behind
// (catch_offset), else the paper's impact.
template <class S>
ImpactPlan<S> adapted_impact(const GaitParameters& p, const Lip& lip, const StepStart& start, const PlannerStateT<S>& s,
                             std::string& reason) {
  using std::sqrt;
  const StepAdaptation& a = p.adaptation;
  const SagittalLipT<S> sag = SagittalLipT<S>::from(lip, s.xc, s.ly);
  const LateralLipT<S> lat = LateralLipT<S>::from(lip, s.yc, s.lx);
  // The next foot expected rise_gain times as far above this one as this one is above the last
  // (StepStart::zs_plus: the trailing foot's height, from the legs; no terrain).
  const double rise = -a.rise_gain * start.zs_plus;
  const auto at = [&](const S& T) {  // the impact T from now on the LIP
    ImpactPlan<S> im;
    im.T = T;
    im.xL = sag.x(lip, T);
    im.x_touchdown = im.xL;
    const StepPlacement<S> pl = place_step<S>(p, lip, im.xL, sag.ly(lip, T), rise);
    im.xc_plus = pl.xc_plus;
    im.zc_dot = pl.zc_dot;
    im.lateral = lateral_target<S>(p, lip, lat, T, im.zc_dot);
    return im;
  };
  // A step behind, due now: the LIP turns the COM back short of the window (pushed back). The foot
  // lands catch_offset behind the COM, plus what a COM moving back needs not to pass back over it
  // (|l_y| / sqrt(g z0)), so the next stance starts with x_c+ > 0 and falls forward. No impact
  // momentum is planned: z_c_dot- = 0 ([PA eq. 16] keeps l_y).
  const auto catch_step = [&](const PlannerStateT<S>& st) {
    ImpactPlan<S> im;
    im.T = S(0);
    im.xL = st.xc;
    const S back = value_of(st.ly) < 0 ? S(-st.ly) / S(std::sqrt(lip.g * lip.z0)) : S(0);
    im.xc_plus = S(a.catch_offset) + back;  // x_s- = x_c- - x_c+: behind the COM
    im.zc_dot = S(0);
    im.lateral = lateral_target<S>(p, lip, lat, S(0), im.zc_dot);
    // The swing trajectories end just behind x_c, so z_s^d is below the ground and the foot goes down.
    im.x_touchdown = value_of(st.xc) - a.due_overshoot > start.xc_plus + 0.02 ? st.xc - S(a.due_overshoot) : S(start.xc_plus + 0.02);
    return im;
  };
  const double xn = nominal_impact_x(p, lip);
  // [PA eq. 25]; NaN when L_y never equals L_y- ahead of the pivot: past it already (pushed
  // forward: the trigger has come, the window's start) or short of it (the window's end).
  S xL = x_at_momentum<S>(lip, s.xc, s.ly, p.Ly_minus);
  xL = std::isfinite(value_of(xL)) ? clamp_scalar<S>(xL, xn - a.impact_window, xn + a.impact_window)
                                   : S(value_of(s.ly) > p.Ly_minus ? xn - a.impact_window : xn + a.impact_window);
  if (value_of(s.xc) >= value_of(xL)) {
    // Past the window's x_c- and the foot not down yet: the impact stays planned where it was, behind
    // the COM (l_y- there from the LIP's energy), so z_s^d is below the ground and the foot goes
    // down, as the paper's trigger does once L_y has passed L_y-. A target that moved on with the
    // COM would make the step's end depend on when the foot lands (the Poincare map then diverged).
    ImpactPlan<S> im = at(S(0));
    im.xL = im.x_touchdown = xL;
    const S ly2 = s.ly * s.ly + S(lip.g * lip.z0) * (xL * xL - s.xc * s.xc);
    const StepPlacement<S> pl = place_step<S>(p, lip, xL, value_of(ly2) > 0 ? S(sqrt(ly2)) : s.ly, rise);
    im.xc_plus = pl.xc_plus;
    im.zc_dot = pl.zc_dot;
    im.lateral = lateral_target<S>(p, lip, lat, S(0), im.zc_dot);
    return im;
  }
  const S T = time_to_reach<S>(lip, sag, xL);
  if (!std::isfinite(value_of(T))) {
    if (a.catch_offset > 0 && value_of(s.xc) >= start.xc_plus + a.catch_min_advance) {
      ImpactPlan<S> c = catch_step(s);
      c.ended_early = true;
      return c;
    }
    return paper_impact<S>(p, lip, s, reason);
  }
  ImpactPlan<S> im = at(T);
  // The step-width bound: if the placement at T is wider, end the step where it reaches the bound
  // (bisection in double, then one Newton step in S so the derivatives are those of the root). A
  // narrower placement (pushed toward the stance foot) waits: the LIP turns the COM back.
  const bool crossing = a.step_cross_max > 0 && value_of(im.lateral.ys()) < -a.step_cross_max;
  if (value_of(im.lateral.ys()) > a.step_width_max || crossing) {
    // The bound reached: y_s- - step_width_max, or -step_cross_max - y_s- for a crossing step.
    const double bound = crossing ? -a.step_cross_max : a.step_width_max, sign = crossing ? -1.0 : 1.0;
    const auto f = [&](double t) { return sign * (value_of(at(S(t)).lateral.ys()) - bound); };
    double lo = 0, hi = value_of(T);
    if (f(lo) >= 0) {
      im = at(S(0));  // beyond the bound already: the step is due now
    } else {
      for (int i = 0; i < 40 && hi - lo > 1e-6; ++i) (f(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
      const double t0 = 0.5 * (lo + hi), h = 1e-5;
      const double df = (f(t0 + h) - f(std::max(t0 - h, 0.0))) / (t0 + h - std::max(t0 - h, 0.0));
      const S ft = S(sign) * (at(S(t0)).lateral.ys() - S(bound));
      im = at(std::abs(df) > 1e-9 ? S(t0) - ft / S(df) : S(t0));
    }
    // In its first min_step_time: not before x_c has advanced min_step_advance, and a slow step
    // (pushed back), which reaches that more than min_step_time from now if at all, not before
    // min_step_time after its start. Older than that, at once: a wait for the advance lets the
    // lateral LIP run on past what the bound's width can catch.
    const double x_earliest = start.xc_plus + a.min_step_advance;
    const bool young = !(a.min_step_time > 0 && s.t - start.t_start >= a.min_step_time);
    if (value_of(im.xL) < x_earliest && young) {
      S t = value_of(s.xc) < x_earliest ? time_to_reach<S>(lip, sag, S(x_earliest)) : S(0);
      // Slow: x_earliest more than min_step_time away (or never reached).
      const double t_min = std::max(0.0, a.min_step_time - (s.t - start.t_start));
      if (a.min_step_time > 0 && !(value_of(t) <= a.min_step_time)) t = value_of(im.T) > t_min ? im.T : S(t_min);
      im = std::isfinite(value_of(t)) ? at(t) : at(S(0));
    }
    // land_on_bound: the bound is the widest step taken, and a step it ends lands on it, however far
    // the capture law has run on. Pushed hard sideways, the COM outruns the leg, and a foot that
    // chases it stays up.
    const S over = S(sign) * (im.lateral.ys() - S(bound));
    if (a.land_on_bound && value_of(over) > 0) im.lateral.yc_star = im.lateral.yc_star - S(sign) * over;
    im.ended_early = value_of(im.T) <= 0;
  }
  // Ended by the width bound and due now: the swing trajectories end just behind x_c, so z_s^d is
  // below the ground and the foot goes down.
  if (value_of(im.T) <= 0) im.x_touchdown = s.xc - S(a.due_overshoot);
  return im;
}

// ALIP foot placement (AlipFootstep, docs/controller.md "ALIP baseline"): a baseline, not the
// paper's controller. The LIP of [PA eq. 8] is the ALIP; in closed form over a time t,
//   l_y(t) = cosh(lt) l_y + z0 l sinh(lt) x_c,   l_x(t) = cosh(lt) l_x - z0 l sinh(lt) y_c.
// The impact is step_time T_s after the step's start (T = T_s - elapsed, 0 once past it); there
// l_y-, l_x- are the LIP's prediction from now (the one-step-ahead prediction of the angular
// momentum about the contact point), kept by the impact: z_c_dot- = 0 in [PA eq. 23], so l_y+ = l_y-
// by [PA eq. 16] and l_x+ = -l_x- by [PA eq. 18] (the next step's mirrored frame). The next step's
// x_c+ and y_c+ are where the LIP from them reaches the symmetric orbit's end-of-step momenta
// after T_s: l_y = Ly_minus, and l_x = -kappa yc_d, kappa = z0 l tanh(l T_s / 2) (the lateral orbit
// of half-width yc_d). On that orbit both are fixed points.
template <class S>
ImpactPlan<S> alip_impact(const GaitParameters& p, const Lip& lip, const StepStart& start, const PlannerStateT<S>& s) {
  const AlipFootstep& a = p.alip;
  const double xn = nominal_impact_x(p, lip);
  const double Ts = a.step_time > 0 ? a.step_time : time_to_impact<double>(lip, p.x_star, p.Ly_star, xn, p.Ly_minus);
  const double Tr = std::max(0.0, Ts - (s.t - start.t_start));
  const SagittalLipT<S> sag = SagittalLipT<S>::from(lip, s.xc, s.ly);
  const LateralLipT<S> lat = LateralLipT<S>::from(lip, s.yc, s.lx);
  const double l = lip.lambda(), zl = p.z0 * l, ch = std::cosh(l * Ts), sh = std::sinh(l * Ts);
  const double kappa = zl * std::tanh(0.5 * l * Ts);
  const auto at = [&](const S& T) {  // the impact T from now, the placements for the next step
    ImpactPlan<S> im;
    im.T = T;
    im.xL = im.x_touchdown = sag.x(lip, T);
    const S ly_minus = sag.ly(lip, T);
    im.xc_plus = clamp_scalar<S>((S(p.Ly_minus) - S(ch) * ly_minus) / S(zl * sh), a.xc_plus_min, a.xc_plus_max);
    im.zc_dot = S(0);
    LateralTarget<S>& t = im.lateral;
    t.yL_minus = lat.y(lip, T);
    t.lx_minus = lat.lx(lip, T);
    t.yc_star = (S(kappa * p.yc_d) - S(ch) * t.lx_minus) / S(zl * sh);
    if (value_of(t.ys()) > a.step_width_max) t.yc_star = S(a.step_width_max) - t.yL_minus;
    return im;
  };
  ImpactPlan<S> im = at(S(Tr));
  // Step-timing adaptation (impact_window > 0): the impact no further than impact_window past the
  // symmetric orbit's x_c-, so a step pushed forward ends early, on the LIP's time to that x_c.
  const double x_last = p.Ly_minus * std::tanh(0.5 * l * Ts) / zl + a.impact_window;
  if (a.impact_window > 0 && value_of(im.xL) > x_last) {
    const S T = value_of(s.xc) < x_last ? time_to_reach<S>(lip, sag, S(x_last)) : S(0);
    if (std::isfinite(value_of(T))) im = at(T);
  }
  // Past its time and the foot not down: the swing ends just behind x_c, so z_s^d is below the
  // ground and the foot goes down (as step adaptation's due step).
  if (value_of(im.T) <= 0) im.x_touchdown = s.xc - S(a.due_overshoot);
  return im;
}

// x_s^d or y_s^d from v0 at x0 to v1 at x0 + span, in powers of x_c: linear, or
// v0 + (v1 - v0) (3 s^2 - 2 s^3) with s = (x_c - x0) / span (zero slope at both ends).
template <class S>
PhasePolynomial<4, S> swing_polynomial(SwingProfile profile, double x0, const S& span, const S& v0, const S& v1) {
  PhasePolynomial<4, S> p;
  const S dv = v1 - v0;
  if (profile == SwingProfile::Linear) {
    p.k[2] = dv / span;
    p.k[3] = v0 - p.k[2] * S(x0);
    return p;
  }
  // v0 + dv h(s), h = c1 s + c2 s^2 + c3 s^3: Smooth 3 s^2 - 2 s^3; Landing s + s^2 - s^3 (the
  // linear profile's slope at the start, zero at the end). In powers of x_c, u = x_c - x0 = s span.
  // Lift: 2 s^2 - s^3, at rest where the foot leaves the ground, the line's slope where it lands.
  const double h1 = profile == SwingProfile::Landing ? 1.0 : 0.0;
  const double h2 = profile == SwingProfile::Smooth ? 3.0 : profile == SwingProfile::Lift ? 2.0 : 1.0;
  const double h3 = profile == SwingProfile::Smooth ? -2.0 : -1.0;
  const S c1 = S(h1) * dv / span, c2 = S(h2) * dv / (span * span), c3 = S(h3) * dv / (span * span * span), a = S(x0);
  p.k[0] = c3;
  p.k[1] = c2 - S(3) * c3 * a;
  p.k[2] = c1 - S(2) * c2 * a + S(3) * c3 * a * a;
  p.k[3] = v0 - c1 * a + c2 * a * a - c3 * a * a * a;
  return p;
}

}  // namespace detail

template <class S>
GaitPlanT<S> plan_step(const GaitParameters& p, double gravity, const StepStart& start, const PlannerStateT<S>& s) {
  GaitPlanT<S> plan;
  const Lip lip{p.z0, gravity};
  plan.xc_plus = start.xc_plus;
  const detail::ImpactPlan<S> im = p.alip.enabled         ? detail::alip_impact<S>(p, lip, start, s)
                                   : p.adaptation.enabled ? detail::adapted_impact<S>(p, lip, start, s, plan.reason)
                                                          : detail::paper_impact<S>(p, lip, s, plan.reason);
  const S xL = im.xL;
  plan.T = im.T;
  plan.xL_minus = xL;
  plan.yL_minus = im.lateral.yL_minus;
  plan.lx_minus = im.lateral.lx_minus;
  plan.yc_star = im.lateral.yc_star;
  // Pre-impact targets. [PA eq. 20]: x_s- = x_c- - x* (x_c+ for x* with step adaptation or ALIP).
  // [PA eq. 23]: z_c_dot- = (Ly* - Ly-) / (x_c- - x*).
  plan.xs_target = xL - im.xc_plus;
  plan.zc_dot_target = im.zc_dot;
  plan.ys_target = im.lateral.ys();
  // Desired trajectories in x_c from the step's start to the predicted impact.
  const double x0 = start.xc_plus;
  S span = im.x_touchdown - S(x0);
  if (value_of(span) < 0.02) {
    if (plan.reason.empty()) plan.reason = "predicted impact too close to the step start";
    span = S(0.02);
  }
  if (p.adaptation.enabled && p.adaptation.due_on_target && im.ended_early) {
    // Ended early and due now (step_adaptation.due_on_target): the targets as they move with the
    // state, x_s- = x_c - x_c+ (slope 1 in x_c), y_s- flat.
    plan.xs_d.k[2] = S(1);
    plan.xs_d.k[3] = plan.xs_target - s.xc;
    plan.ys_d.k[3] = plan.ys_target;
  } else {
    plan.xs_d = detail::swing_polynomial<S>(p.swing_profile, x0, span, S(start.xs_plus), plan.xs_target);
    plan.ys_d = detail::swing_polynomial<S>(p.swing_profile, x0, span, S(start.ys_plus), plan.ys_target);
  }
  // [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30]: zero at x0 and x0 + span, apex zs_max at the midpoint.
  // With lift_from_foot, the parabola rides on the line from the foot's start height z0 (if above
  // the stance foot) at x0 to zero at x0 + span: z_s^d = a (x - x0)(x - x1) + z0 (x1 - x) / span.
  const S x1 = S(x0) + span, a = S(-4 * p.zs_max) / (span * span);
  const double z0 = p.late_touchdown.lift_from_foot ? std::max(start.zs_plus, 0.0) : 0.0;
  const S b = S(-z0) / span;
  plan.zs_d.k[0] = a;
  plan.zs_d.k[1] = -a * (S(x0) + x1) + b;
  plan.zs_d.k[2] = a * S(x0) * x1 - b * x1;
  // z_c^d: z0, the paper's; with com_from_start and the COM below z0 at the step's start (after a
  // step up, uphill), from there to z0 at x_end, at rest at both ends.
  if (p.late_touchdown.com_from_start && start.zc_plus < p.z0)
    plan.zc_d = detail::swing_polynomial<S>(SwingProfile::Smooth, x0, span, S(start.zc_plus), S(p.z0));
  else
    plan.zc_d.k[3] = S(p.z0);
  plan.x_end = x1;
  plan.swing_reach = p.late_touchdown.enabled ? p.late_touchdown.swing_reach : 0.0;
  plan.descent_slope = p.late_touchdown.descent_slope;
  plan.valid = plan.reason.empty();
  return plan;
}

}  // namespace pivot
