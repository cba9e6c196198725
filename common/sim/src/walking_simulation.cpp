#include "pivot/sim/walking_simulation.hpp"

#include <stdexcept>

#include "pivot/model/joint_map.hpp"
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
  reset_delay();
}

void WalkingSimulation::set_command_delay(const CommandDelay& delay) {
  if (delay.ticks < 0) throw std::invalid_argument("command delay must be >= 0 ticks, not " + std::to_string(delay.ticks));
  if (delay.anticipation_s < 0) throw std::invalid_argument("impact anticipation horizon must be >= 0 s");
  delay.arbiter.validate();
  delay_ = delay;
  reset_delay();
}

void WalkingSimulation::reset_delay() {
  in_flight_.clear();
  seq_ = stance_first_seq_ = 0;
  if (!delay_ || delay_->ticks == 0) {
    arbiter_.reset();
    anticipation_.reset();
    return;
  }
  arbiter_.emplace(delay_->arbiter);
  anticipation_ =
      delay_->anticipation_s > 0 ? std::make_unique<ImpactAnticipation>(model_, controller_config_, delay_->anticipation_s) : nullptr;
}

// The delayed loop: this tick's answer leaves now and arrives delay ticks on; the plant's
// arbiter decides with what has arrived (sample numbers as the plant service counts them).
StepEvents WalkingSimulation::delayed_step(TickRecord& r, const CanonicalState& used, unsigned step, Leg stance) {
  const std::uint64_t sample = seq_++;
  JointCommandSample c;
  c.seq = c.sensor_seq = sample;
  c.mode = CommandMode::Torque;
  c.torque = physical_from_actuated(r.control.u, stance);
  c.sender = "sim";
  c.writer = 1;
  c.writer_rank = delay_->arbiter.ownership.max_rank;
  if (anticipation_)
    if (const auto a = anticipation_->answer(stance, step, used.q, used.qd, controller_->gait())) c.impact_torque = a->torque;
  in_flight_.push_back(std::move(c));
  const double now = plant_->time();
  while (!in_flight_.empty() && in_flight_.front().sensor_seq + static_cast<std::uint64_t>(delay_->ticks) <= sample) {
    arbiter_->offer(in_flight_.front(), sample, now);
    in_flight_.pop_front();
  }
  const TickDecision d = arbiter_->tick(sample, stance_first_seq_, now, joint_readings(plant_->bodies()).velocity);
  if (d.source == TickSource::Hold) {  // nothing arrived yet: the plant holds its state
    r.u = JointVector::Zero();
    return StepEvents{};
  }
  r.u = actuated_from_physical(d.torque, r.stance);
  const StepEvents ev = plant_->step(d.torque);
  if (ev.impact) stance_first_seq_ = seq_;  // the next sample is the new stance's first
  return ev;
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
  const StepEvents ev = arbiter_ ? delayed_step(r, used, step, stance) : plant_->step(physical_from_actuated(r.u, stance));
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
