#include "pivot/controller/gait_parameters_loader.hpp"

namespace pivot {

GaitParameters load_gait_parameters(const YamlReader& r) {
  r.only_keys({"z0", "x_star", "yc_d", "Ly_star", "Ly_minus", "Lx_d", "rho", "zs_max", "u_max", "lateral_law", "lateral_gain",
               "swing_profile", "step_adaptation", "late_touchdown", "alip_footstep"});
  GaitParameters g;
  g.z0 = r.number("z0", g.z0);
  g.x_star = r.number("x_star", g.x_star);
  g.yc_d = r.number("yc_d", g.yc_d);
  g.Ly_star = r.number("Ly_star", g.Ly_star);
  g.Ly_minus = r.number("Ly_minus", g.Ly_minus);
  g.Lx_d = r.number("Lx_d", g.Lx_d);
  g.rho = r.number("rho", g.rho);
  g.zs_max = r.number("zs_max", g.zs_max);
  g.u_max = r.number("u_max", g.u_max);
  g.lateral_gain = r.number("lateral_gain", g.lateral_gain);
  const std::string law = r.text("lateral_law", "paper");
  if (law == "paper")
    g.lateral_law = LateralLaw::Paper;
  else if (law == "paper_as_printed")
    g.lateral_law = LateralLaw::PaperAsPrinted;
  else if (law == "capture")
    g.lateral_law = LateralLaw::Capture;
  else
    r.fail("lateral_law", "must be 'paper', 'paper_as_printed' or 'capture', got '" + law + "'");
  const std::string profile = r.text("swing_profile", "linear");
  if (profile == "linear")
    g.swing_profile = SwingProfile::Linear;
  else if (profile == "smooth")
    g.swing_profile = SwingProfile::Smooth;
  else if (profile == "landing")
    g.swing_profile = SwingProfile::Landing;
  else if (profile == "lift")
    g.swing_profile = SwingProfile::Lift;
  else
    r.fail("swing_profile", "must be 'linear', 'smooth', 'landing' or 'lift', got '" + profile + "'");
  if (r.has("step_adaptation")) {
    const YamlReader a = r.child("step_adaptation");
    a.only_keys({"enabled", "impact_window", "zc_dot_min", "zc_dot_max", "xc_plus_min", "xc_plus_max", "step_width_max", "min_step_advance",
                 "min_step_time", "low_energy_margin", "catch_offset", "catch_min_advance", "step_cross_max", "due_overshoot", "rise_gain",
                 "land_on_bound", "due_on_target"});
    StepAdaptation& s = g.adaptation;
    s.enabled = a.boolean("enabled", s.enabled);
    s.impact_window = a.number("impact_window", s.impact_window);
    s.zc_dot_min = a.number("zc_dot_min", s.zc_dot_min);
    s.zc_dot_max = a.number("zc_dot_max", s.zc_dot_max);
    s.xc_plus_min = a.number("xc_plus_min", s.xc_plus_min);
    s.xc_plus_max = a.number("xc_plus_max", s.xc_plus_max);
    s.step_width_max = a.number("step_width_max", s.step_width_max);
    s.min_step_advance = a.number("min_step_advance", s.min_step_advance);
    s.min_step_time = a.number("min_step_time", s.min_step_time);
    s.low_energy_margin = a.number("low_energy_margin", s.low_energy_margin);
    s.catch_offset = a.number("catch_offset", s.catch_offset);
    s.step_cross_max = a.number("step_cross_max", s.step_cross_max);
    s.land_on_bound = a.boolean("land_on_bound", s.land_on_bound);
    s.catch_min_advance = a.number("catch_min_advance", s.catch_min_advance);
    s.due_overshoot = a.number("due_overshoot", s.due_overshoot);
    s.due_on_target = a.boolean("due_on_target", s.due_on_target);
    s.rise_gain = a.number("rise_gain", s.rise_gain);
    if (!(s.rise_gain >= 0 && s.rise_gain <= 2)) a.fail("rise_gain", "must be in 0 .. 2");
  }
  if (r.has("late_touchdown")) {
    const YamlReader a = r.child("late_touchdown");
    a.only_keys({"enabled", "swing_reach", "descent_slope", "lift_from_foot", "com_from_start"});
    g.late_touchdown.enabled = a.boolean("enabled", g.late_touchdown.enabled);
    g.late_touchdown.swing_reach = a.number("swing_reach", g.late_touchdown.swing_reach);
    g.late_touchdown.descent_slope = a.number("descent_slope", g.late_touchdown.descent_slope);
    g.late_touchdown.lift_from_foot = a.boolean("lift_from_foot", g.late_touchdown.lift_from_foot);
    g.late_touchdown.com_from_start = a.boolean("com_from_start", g.late_touchdown.com_from_start);
  }
  if (r.has("alip_footstep")) {
    const YamlReader a = r.child("alip_footstep");
    a.only_keys({"enabled", "step_time", "xc_plus_min", "xc_plus_max", "step_width_max", "due_overshoot", "impact_window"});
    AlipFootstep& f = g.alip;
    f.enabled = a.boolean("enabled", f.enabled);
    f.step_time = a.number("step_time", f.step_time);
    f.xc_plus_min = a.number("xc_plus_min", f.xc_plus_min);
    f.xc_plus_max = a.number("xc_plus_max", f.xc_plus_max);
    f.step_width_max = a.number("step_width_max", f.step_width_max);
    f.due_overshoot = a.number("due_overshoot", f.due_overshoot);
    f.impact_window = a.number("impact_window", f.impact_window);
  }
  return r.validated(g);
}

}  // namespace pivot
