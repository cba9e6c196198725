#include "pivot/controller/controller_config_loader.hpp"

#include <cstdlib>

namespace pivot {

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
