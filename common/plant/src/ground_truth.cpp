#include "pivot/plant/ground_truth.hpp"

#include <cmath>

namespace pivot {

GroundTruthSample ground_truth(const Plant& plant, std::uint64_t seq, std::uint64_t rejected_commands) {
  const BipedModel& model = plant.model();
  GroundTruthSample g;
  g.seq = seq;
  g.stamp_ns = std::llround(plant.time() * 1e9);  // the plant clock (real time follows the wall clock)
  g.sim_time = plant.time();
  g.frame = plant.frame();
  g.stance = g.frame.stance;
  g.step_index = plant.step_index();
  g.bodies = plant.bodies();
  g.state = state_from_bodies(g.frame, g.bodies);
  const RobotParameters& p = model.params();
  const double masses[kNumLinks] = {p.torso_mass, p.femur_mass, p.tibia_mass, p.femur_mass, p.tibia_mass};
  for (int l = 0; l < kNumLinks; ++l) {
    g.com += masses[l] * g.bodies[l].p;
    g.com_velocity += masses[l] * g.bodies[l].v;
  }
  g.com /= model.total_mass();
  g.com_velocity /= model.total_mass();
  g.com_stance = g.frame.point_from_world(g.com);
  g.com_velocity_stance = g.frame.vector_from_world(g.com_velocity);
  g.angular_momentum = model.angular_momentum<double>(g.state.q, g.state.qd);  // [PA eq. 1]
  g.pivot_force = g.frame.vector_from_world(plant.pivot_force());
  g.applied_torque = plant.applied_torque();
  g.clamped_commands = plant.clamped_count();
  g.rejected_commands = rejected_commands;
  g.fallen = plant.fallen();
  g.fall_reason = plant.fall_reason();
  g.feet = plant.feet();
  g.contact_model = contact_model_name(plant.config().contact);
  return g;
}

}  // namespace pivot
