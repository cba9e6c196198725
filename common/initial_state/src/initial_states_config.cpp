#include "pivot/initial_state/initial_states_config.hpp"

#include "pivot/model/robot_parameters_config.hpp"

namespace pivot {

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

}  // namespace pivot
