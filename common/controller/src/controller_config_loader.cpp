#include "pivot/controller/controller_config_loader.hpp"

#include <cstdlib>

namespace pivot {

GaitParameters load_gait_parameters(const YamlReader& r) {
  r.only_keys({"z0", "x_star", "yc_d", "Ly_star", "Ly_minus", "Lx_d", "rho", "zs_max", "u_max", "lateral_law", "lateral_gain",
               "step_adaptation", "late_touchdown", "alip_footstep"});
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
  if (r.has("step_adaptation")) {
    const YamlReader a = r.child("step_adaptation");
    a.only_keys({"enabled", "impact_window", "zc_dot_min", "zc_dot_max", "xc_plus_min", "xc_plus_max", "step_width_max", "min_step_advance",
                 "due_overshoot"});
    StepAdaptation& s = g.adaptation;
    s.enabled = a.boolean("enabled", s.enabled);
    s.impact_window = a.number("impact_window", s.impact_window);
    s.zc_dot_min = a.number("zc_dot_min", s.zc_dot_min);
    s.zc_dot_max = a.number("zc_dot_max", s.zc_dot_max);
    s.xc_plus_min = a.number("xc_plus_min", s.xc_plus_min);
    s.xc_plus_max = a.number("xc_plus_max", s.xc_plus_max);
    s.step_width_max = a.number("step_width_max", s.step_width_max);
    s.min_step_advance = a.number("min_step_advance", s.min_step_advance);
    s.due_overshoot = a.number("due_overshoot", s.due_overshoot);
  }
  if (r.has("late_touchdown")) {
    const YamlReader a = r.child("late_touchdown");
    a.only_keys({"enabled", "swing_reach", "descent_slope"});
    g.late_touchdown.enabled = a.boolean("enabled", g.late_touchdown.enabled);
    g.late_touchdown.swing_reach = a.number("swing_reach", g.late_touchdown.swing_reach);
    g.late_touchdown.descent_slope = a.number("descent_slope", g.late_touchdown.descent_slope);
  }
  if (r.has("alip_footstep")) {
    const YamlReader a = r.child("alip_footstep");
    a.only_keys({"enabled", "step_time", "xc_plus_min", "xc_plus_max", "step_width_max", "due_overshoot"});
    AlipFootstep& f = g.alip;
    f.enabled = a.boolean("enabled", f.enabled);
    f.step_time = a.number("step_time", f.step_time);
    f.xc_plus_min = a.number("xc_plus_min", f.xc_plus_min);
    f.xc_plus_max = a.number("xc_plus_max", f.xc_plus_max);
    f.step_width_max = a.number("step_width_max", f.step_width_max);
    f.due_overshoot = a.number("due_overshoot", f.due_overshoot);
  }
  return r.validated(g);
}

ControllerConfig load_controller_config(const YamlReader& r) {
  r.only_keys({"gait", "mpc", "qp_period_ticks", "contact", "lie_derivatives", "async_qp"});
  ControllerConfig c;
  if (r.has("gait")) c.gait = load_gait_parameters(r.child("gait"));
  if (r.has("mpc")) {
    const YamlReader m = r.child("mpc");
    m.only_keys({"dt", "epsilon", "r", "max_horizon", "slack_weight", "ipopt_max_iter", "bounds"});
    c.mpc.dt = m.number("dt", c.mpc.dt);
    c.mpc.epsilon = m.number("epsilon", c.mpc.epsilon);
    c.mpc.r = m.number("r", c.mpc.r);
    c.mpc.max_horizon = static_cast<int>(m.integer("max_horizon", c.mpc.max_horizon));
    c.mpc.slack_weight = m.number("slack_weight", c.mpc.slack_weight);
    c.mpc.ipopt_max_iter = static_cast<int>(m.integer("ipopt_max_iter", c.mpc.ipopt_max_iter));
    const std::string b = m.text("bounds", c.mpc.bounds_all_steps ? "all_steps" : "first_step");
    if (b != "all_steps" && b != "first_step") m.fail("bounds", "must be 'all_steps' or 'first_step', got '" + b + "'");
    c.mpc.bounds_all_steps = b == "all_steps";
  }
  c.qp_period_ticks = static_cast<int>(r.integer("qp_period_ticks", c.qp_period_ticks));
  const std::string lie = r.text("lie_derivatives", "frozen");
  if (lie != "frozen" && lie != "exact") r.fail("lie_derivatives", "must be 'frozen' or 'exact', got '" + lie + "'");
  c.exact_lie_derivatives = lie == "exact";
  c.async_qp = r.boolean("async_qp", c.async_qp);
  if (r.has("contact")) {
    const YamlReader k = r.child("contact");
    k.only_keys({"enabled", "fz_min", "friction", "torsional_friction"});
    c.contact_constraints = k.boolean("enabled", c.contact_constraints);
    c.fz_min = k.number("fz_min", c.fz_min);
    c.friction = k.number("friction", c.friction);
    c.torsional_friction = k.number("torsional_friction", c.torsional_friction);
  }
  return r.validated(c);
}

ControllerConfig load_controller_config(const std::string& path) { return load_controller_config(YamlReader::from_file(path)); }

std::string resolve_controller(const std::string& name_or_file) {
  if (name_or_file == "default") return resolve_config("controller.yaml");
  const bool bare = !name_or_file.empty() && name_or_file.find('/') == std::string::npos && name_or_file.find('.') == std::string::npos;
  return resolve_config(bare ? name_or_file + ".yaml" : name_or_file);
}

std::string service_controller(const YamlReader& service_config) {
  if (const char* e = std::getenv("PIVOT_CONTROLLER"); e && *e) return resolve_controller(e);
  return resolve_controller(service_config.text("controller", "controller.yaml"));
}

}  // namespace pivot
