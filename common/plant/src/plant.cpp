#include "pivot/plant/plant.hpp"

#include <algorithm>
#include <cmath>

namespace pivot {

Plant::Plant(const BipedModel& model, const PlantConfig& config) : model_(model), config_(config) {
  config_.validate();
  rng_.seed(config_.noise.seed);
}

void Plant::reset_common(const StanceFrame& frame, const RobotBodies& b) {
  frame_ = frame;
  time_ = 0;
  step_index_ = 0;
  fall_reason_.clear();
  swing_max_height_ = clearance(foot_position(model_, b, other(frame.stance)));
  pivot_force_.setZero();
  feet_ = {};
  pivot_yaw_moment_ = 0;
  impact_impulse_.setZero();
  torso_accel_.setZero();
  applied_torque_.setZero();
  push_remaining_ = 0;
}

std::array<FootContact, 2> Plant::feet() const {
  if (config_.contact == ContactModel::Frictional) return feet_;
  std::array<FootContact, 2> f;
  FootContact& stance = f[frame_.stance == Leg::Right ? 0 : 1];
  stance.contact = true;
  stance.force = pivot_force_;
  stance.yaw_moment = pivot_yaw_moment_;
  return f;
}

void Plant::push(int physical_link, const Eigen::Vector3d& force, double duration) {
  push_link_ = physical_link;
  push_ = force;
  push_remaining_ = duration;
}

Eigen::Vector3d Plant::push_force(int link) const { return (push_remaining_ > 0 && link == push_link_) ? push_ : Eigen::Vector3d::Zero(); }

void Plant::advance_push(double dt) {
  if (push_remaining_ > 0) push_remaining_ -= dt;
}

void Plant::clamp_torque(const JointVector& physical_torque, StepEvents& ev) {
  const double limit = model_.params().torque_limit;
  for (int i = 0; i < kNumActuated; ++i) {
    const double t = physical_torque(i);
    applied_torque_(i) = std::clamp(t, -limit, limit);
    if (std::abs(t) > limit) ev.clamped = true;
  }
  if (ev.clamped) ++clamped_count_;
}

double Plant::clearance(const Eigen::Vector3d& p) const {
  return config_.terrain.flat() ? p.z() : p.z() - config_.terrain.height(p.x(), p.y());
}

bool Plant::impact_condition(const RobotBodies& b, double* foot_z) const {
  const Leg swing = other(frame_.stance);
  const Eigen::Vector3d foot = foot_position(model_, b, swing);
  if (foot_z) *foot_z = foot.z();
  const double lifted = std::max(swing_max_height_, clearance(foot));
  return lifted > config_.lift_height && foot.z() <= 0 && foot_velocity(model_, b, swing).z() < 0;
}

void Plant::check_fall(StepEvents& ev) {
  const RobotBodies b = bodies();
  const Leg swing = other(frame_.stance);
  const Eigen::Vector3d foot = foot_position(model_, b, swing);
  swing_max_height_ = std::max(swing_max_height_, clearance(foot));
  const RobotParameters& p = model_.params();
  const BodyState& torso = b[kPhysTorso];
  if (clearance(torso.p) < config_.min_torso_height) fall_reason_ = "torso below min_torso_height";
  for (int sx = -1; sx <= 1 && fall_reason_.empty(); sx += 2)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int sz = -1; sz <= 1; sz += 2) {
        // The torso box is centred on the torso COM (uniform-solid inertia).
        const Eigen::Vector3d corner = torso.p + torso.R * (0.5 * p.torso_box.cwiseProduct(Eigen::Vector3d(sx, sy, sz)));
        if (clearance(corner) < 0) fall_reason_ = "torso touches the ground";
      }
  const int femur[2] = {kPhysRightFemur, kPhysLeftFemur};
  for (int leg = 0; leg < 2 && fall_reason_.empty(); ++leg) {
    const BodyState& f = b[femur[leg]];
    const Eigen::Vector3d knee = f.p - f.R * Eigen::Vector3d(0, 0, p.femur_length - p.femur_com);
    if (clearance(knee) < 0) fall_reason_ = std::string(leg == 0 ? "right" : "left") + " knee touches the ground";
  }
  if (fall_reason_.empty() && clearance(foot) < -config_.scuff_depth)
    fall_reason_ = std::string(leg_name(swing)) + " foot scuffs the ground";
  const Eigen::Vector3d stance = foot_position(model_, b, frame_.stance);
  if (fall_reason_.empty() && !config_.terrain.flat() && !config_.terrain.inside(stance.x(), stance.y()))
    fall_reason_ = "the stance foot left the terrain's extent";
  if (!fall_reason_.empty()) ev.fell = true;
}

SensorSample Plant::sensors() {
  const RobotBodies b = bodies();
  const JointReadings j = joint_readings(b);
  SensorSample s;
  s.joint_position = j.position;
  s.joint_velocity = j.velocity;
  s.joint_torque = applied_torque_;
  const BodyState& torso = b[kPhysTorso];
  s.imu_orientation = Eigen::Quaterniond(torso.R).normalized();
  s.imu_angular_velocity = torso.R.transpose() * torso.w;
  s.imu_linear_acceleration = torso.R.transpose() * (torso_accel_ + Eigen::Vector3d(0, 0, model_.params().gravity));
  const std::array<FootContact, 2> f = feet();
  for (int i = 0; i < 2; ++i) {
    s.foot_contact[i] = f[i].contact;
    s.foot_normal_force[i] = f[i].contact ? std::max(0.0, f[i].normal_force()) : 0.0;
  }
  const SensorNoise& n = config_.noise;
  if (n.enabled()) {
    std::normal_distribution<double> g(0.0, 1.0);
    for (int i = 0; i < kNumActuated; ++i) {
      if (n.encoder_resolution > 0) s.joint_position(i) = std::round(s.joint_position(i) / n.encoder_resolution) * n.encoder_resolution;
      s.joint_velocity(i) += n.encoder_velocity_std * g(rng_);
      s.joint_torque(i) += n.torque_std * g(rng_);
    }
    for (int k = 0; k < 3; ++k) {
      s.imu_angular_velocity(k) += n.gyro_bias + n.gyro_std * g(rng_);
      s.imu_linear_acceleration(k) += n.accel_bias + n.accel_std * g(rng_);
    }
    if (n.orientation_std > 0 || n.orientation_bias != 0) {  // a small rotation in the torso frame
      Eigen::Vector3d e(n.orientation_bias, n.orientation_bias, 0);
      if (n.orientation_std > 0)
        for (int k = 0; k < 3; ++k) e(k) += n.orientation_std * g(rng_);
      if (e.norm() > 0)
        s.imu_orientation = (s.imu_orientation * Eigen::Quaterniond(Eigen::AngleAxisd(e.norm(), e.normalized()))).normalized();
    }
  }
  return s;
}

}  // namespace pivot
