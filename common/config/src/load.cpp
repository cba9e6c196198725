#include "pivot/config/load.hpp"

namespace pivot {

ServiceSection load_service_section(const YamlReader& config, const std::string& default_name) {
  ServiceSection out;
  out.name = default_name;
  if (!config.has("service")) return out;
  const YamlReader s = config.child("service");
  s.only_keys({"name", "domain", "status_period_s"});
  out.name = s.text("name", out.name);
  out.domain = static_cast<int>(s.integer("domain", out.domain));
  out.status_period_s = s.number("status_period_s", out.status_period_s);
  if (out.status_period_s <= 0) s.fail("status_period_s", "must be > 0");
  if (out.domain < 0 || out.domain > 232) s.fail("domain", "must be 0..232");
  return out;
}

RobotParameters load_robot_parameters(const YamlReader& r) {
  r.only_keys({"torso", "femur", "tibia", "hip_half_width", "torque_limit", "gravity"});
  RobotParameters p;
  const YamlReader torso = r.child("torso");
  torso.only_keys({"mass", "box", "com_height"});
  p.torso_mass = torso.number("mass");
  p.torso_box = torso.vector("box", 3);
  p.torso_com_height = torso.number("com_height");
  p.hip_half_width = r.number("hip_half_width");
  const YamlReader femur = r.child("femur");
  femur.only_keys({"mass", "length", "com", "radius"});
  p.femur_mass = femur.number("mass");
  p.femur_length = femur.number("length");
  p.femur_com = femur.number("com");
  p.femur_radius = femur.number("radius");
  const YamlReader tibia = r.child("tibia");
  tibia.only_keys({"mass", "length", "com", "radius"});
  p.tibia_mass = tibia.number("mass");
  p.tibia_length = tibia.number("length");
  p.tibia_com = tibia.number("com");
  p.tibia_radius = tibia.number("radius");
  p.torque_limit = r.number("torque_limit");
  p.gravity = r.number("gravity", p.gravity);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.origin() + ": " + e.what());
  }
  return p;
}

RobotParameters load_robot_parameters(const std::string& path) { return load_robot_parameters(YamlReader::from_file(path)); }

PlantConfig load_plant_config(const YamlReader& r) {
  r.only_keys({"physics_rate_hz", "impact_substep_s", "friction_coefficient", "lift_height", "scuff_depth",
               "min_torso_height", "exact_impact_time", "erp", "cfm", "noise"});
  PlantConfig c;
  c.physics_rate_hz = r.number("physics_rate_hz", c.physics_rate_hz);
  c.impact_substep_s = r.number("impact_substep_s", c.impact_substep_s);
  c.friction_coefficient = r.number("friction_coefficient", c.friction_coefficient);
  c.lift_height = r.number("lift_height", c.lift_height);
  c.scuff_depth = r.number("scuff_depth", c.scuff_depth);
  c.min_torso_height = r.number("min_torso_height", c.min_torso_height);
  c.exact_impact_time = r.boolean("exact_impact_time", c.exact_impact_time);
  c.erp = r.number("erp", c.erp);
  c.cfm = r.number("cfm", c.cfm);
  if (r.has("noise")) {
    const YamlReader n = r.child("noise");
    n.only_keys({"encoder_resolution", "encoder_velocity_std", "gyro_std", "gyro_bias", "accel_std", "accel_bias",
                 "torque_std", "seed"});
    SensorNoise& s = c.noise;
    s.encoder_resolution = n.number("encoder_resolution", 0);
    s.encoder_velocity_std = n.number("encoder_velocity_std", 0);
    s.gyro_std = n.number("gyro_std", 0);
    s.gyro_bias = n.number("gyro_bias", 0);
    s.accel_std = n.number("accel_std", 0);
    s.accel_bias = n.number("accel_bias", 0);
    s.torque_std = n.number("torque_std", 0);
    s.seed = static_cast<std::uint64_t>(n.integer("seed", 1));
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.origin() + ": " + e.what());
  }
  return c;
}

Leg parse_leg(const YamlReader& r, const std::string& key) {
  const std::string s = r.text(key);
  if (s == "right") return Leg::Right;
  if (s == "left") return Leg::Left;
  r.fail(key, "must be 'right' or 'left', got '" + s + "'");
}

InitialStates load_initial_states(const YamlReader& r, const BipedModel& model) {
  r.only_keys({"states"});
  const YamlReader states = r.child("states");
  InitialStates out;
  for (const std::string& name : states.keys()) {
    const YamlReader s = states.child(name);
    s.only_keys({"stance", "q", "qd", "post_impact"});
    InitialState st;
    st.name = name;
    st.stance = parse_leg(s, "stance");
    if (s.has("post_impact")) {
      if (s.has("q") || s.has("qd")) s.fail("post_impact", "cannot be combined with q/qd");
      const YamlReader t = s.child("post_impact");
      t.only_keys({"com", "momentum_per_mass", "com_vertical_velocity", "swing_foot", "swing_foot_velocity", "guess"});
      PostImpactTargets pt;
      pt.com = t.vector("com", 3);
      pt.momentum_per_mass = t.vector("momentum_per_mass", 2);
      pt.com_vertical_velocity = t.number("com_vertical_velocity", 0);
      pt.swing_foot = t.vector("swing_foot", 3);
      pt.swing_foot_velocity = t.vector("swing_foot_velocity", Eigen::VectorXd(Eigen::Vector3d(0, 0, 0.1)));
      pt.guess = t.vector("guess", kNumQ);
      try {
        st.state = solve_post_impact_state(model, pt).state;
      } catch (const std::runtime_error& e) {
        s.fail("post_impact", e.what());
      }
      st.solved = true;
    } else {
      st.state.q = s.vector("q", kNumQ);
      st.state.qd = s.vector("qd", Eigen::VectorXd(Eigen::VectorXd::Zero(kNumQ)));
    }
    out[name] = st;
  }
  if (out.empty()) states.fail("", "must define at least one state");
  return out;
}

InitialStates load_initial_states(const std::string& path, const BipedModel& model) {
  return load_initial_states(YamlReader::from_file(path), model);
}

GaitParameters load_gait_parameters(const YamlReader& r) {
  r.only_keys({"z0", "x_star", "yc_d", "Ly_star", "Ly_minus", "Lx_d", "rho", "zs_max", "u_max", "lateral_law", "lateral_gain"});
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
  if (law == "paper") g.lateral_law = LateralLaw::Paper;
  else if (law == "capture") g.lateral_law = LateralLaw::Capture;
  else r.fail("lateral_law", "must be 'paper' or 'capture', got '" + law + "'");
  try {
    g.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.origin() + ": " + e.what());
  }
  return g;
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
    k.only_keys({"enabled", "fz_min", "friction"});
    c.contact_constraints = k.boolean("enabled", c.contact_constraints);
    c.fz_min = k.number("fz_min", c.fz_min);
    c.friction = k.number("friction", c.friction);
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.origin() + ": " + e.what());
  }
  return c;
}

ControllerConfig load_controller_config(const std::string& path) { return load_controller_config(YamlReader::from_file(path)); }

}  // namespace pivot
