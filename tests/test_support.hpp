#pragma once
// Shared fixtures for Pivot's tests: the project's robot, random states, seeded generators.
#include <random>

#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/plant/plant_config_loader.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/model/body_states.hpp"

namespace pivot::test {

inline const BipedModel& robot() {
  static const BipedModel model(load_robot_parameters(resolve_config("robot.yaml")));
  return model;
}

// plant.yaml's physics section (frictional contact by default).
inline PlantConfig plant_physics() { return load_plant_config(YamlReader::from_file(resolve_config("plant.yaml")).child("physics")); }

// The same with the paper's pinned pivot: for the tests of the paper's model (exact momentum
// transfer, the post-impact drift, the orbit's multipliers), which a sliding foot does not have.
inline PlantConfig pinned_plant_physics() {
  PlantConfig c = plant_physics();
  c.contact = ContactModel::Pinned;
  return c;
}

// Random configuration near a walking posture (angles within +-spread of a crouch), with the
// swing foot and every body above the ground.
inline Eigen::VectorXd random_posture(std::mt19937& rng, double spread = 0.25) {
  std::uniform_real_distribution<double> u(-spread, spread);
  Eigen::VectorXd q(kNumQ);
  const double base[kNumQ] = {0.0, 0.05, -0.5, 0.45, 0.0, 0.0, 0.1, 0.5};
  for (;;) {
    for (int i = 0; i < kNumQ; ++i) q(i) = base[i] + u(rng);
    if (robot().swing_foot<double>(q).z() > 0.03) return q;
  }
}

inline Eigen::VectorXd random_velocity(std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(kNumQ);
  for (int i = 0; i < kNumQ; ++i) v(i) = u(rng);
  return v;
}

}  // namespace pivot::test
