#include "pivot/sim/walking_simulation.hpp"

#include "pivot/sim/run_statistics.hpp"

namespace pivot {

WalkingSimulation::WalkingSimulation(const BipedModel& model, const PlantConfig& plant, const ControllerConfig& controller,
                                     PlantEngine engine)
    : WalkingSimulation(model, model, plant, controller, engine) {}

WalkingSimulation::WalkingSimulation(const BipedModel& model, const BipedModel& plant_model, const PlantConfig& plant,
                                     const ControllerConfig& controller, PlantEngine engine)
    : model_(model),
      plant_model_(plant_model),
      controller_config_(controller),
      plant_(make_plant(engine, plant_model, plant)),
      controller_(std::make_unique<WalkingController>(model, controller)) {}

void WalkingSimulation::reset(Leg stance, const CanonicalState& s) {
  StanceFrame f;
  f.stance = stance;
  plant_->reset(f, s.q, s.qd);
  controller_ = std::make_unique<WalkingController>(model_, controller_config_);
  if (estimator_config_) estimator_ = std::make_unique<StateEstimator>(model_, *estimator_config_, stance);
}

void WalkingSimulation::use_estimator(const EstimatorConfig& config) {
  estimator_config_ = config;
  estimator_ = std::make_unique<StateEstimator>(model_, config, plant_->frame().stance);
}

StepEvents WalkingSimulation::tick() {
  TickRecord& r = last_;
  r.t = plant_->time();
  r.step = plant_->step_index();
  const StanceFrame& f = plant_->frame();
  r.stance = f.stance;
  r.state = plant_->state();
  CanonicalState used = r.state;
  unsigned step = r.step;
  Leg stance = f.stance;
  if (estimator_) {
    const Estimate e = estimator_->update(plant_->sensors());
    used = e.state;
    step = e.step_index;
    stance = e.stance;
  }
  const Eigen::VectorXd& q = r.state.q;
  const Eigen::VectorXd& qd = r.state.qd;
  r.com = plant_model_.com<double>(q);
  r.com_vel = plant_model_.com_velocity<double>(q, qd);
  r.L = plant_model_.angular_momentum<double>(q, qd);
  r.pivot_force = f.vector_from_world(plant_->pivot_force());
  r.feet = plant_->feet();
  r.control = controller_->update(r.t, step, used.q, used.qd);
  r.u = r.control.u;
  r.figure = figure_points(plant_model_, f, q);
  const StepEvents ev = plant_->step(physical_from_actuated(r.u, stance));
  if (on_tick) on_tick(r);
  return ev;
}

std::optional<CanonicalState> WalkingSimulation::run_to_impact(double max_seconds) {
  const double t_end = plant_->time() + max_seconds;
  while (plant_->time() < t_end) {
    const StepEvents ev = tick();
    if (ev.fell) return std::nullopt;
    if (ev.impact) return plant_->state();
  }
  return std::nullopt;
}

CanonicalState perturbed_state(const CanonicalState& s, std::mt19937& rng, double velocity_fraction, double torso_angle) {
  std::uniform_real_distribution<double> uv(-velocity_fraction, velocity_fraction), ua(-torso_angle, torso_angle);
  CanonicalState p = s;
  for (int i = 0; i < kNumQ; ++i) p.qd(i) *= 1 + uv(rng);
  const double d_roll = ua(rng), d_pitch = ua(rng);
  p.q(4) += d_roll;   // theta_x = q1 + q5
  p.q(5) -= d_roll;   // swing hip roll keeps the swing leg's orientation
  p.q(3) += d_pitch;  // theta_y = q2 + q3 + q4
  p.q(6) -= d_pitch;
  return p;
}

}  // namespace pivot
