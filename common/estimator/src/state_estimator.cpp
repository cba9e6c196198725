#include "pivot/estimator/state_estimator.hpp"

#include <cmath>
#include <stdexcept>

namespace pivot {

void EstimatorConfig::validate() const {
  auto check = [](bool ok, const char* name, double v) {
    if (!ok || !std::isfinite(v))
      throw std::invalid_argument(std::string("estimator parameter '") + name + "' out of range: " + std::to_string(v));
  };
  check(contact_force_on >= 0, "contact_force_on", contact_force_on);
  check(min_stance_s >= 0 && min_stance_s < 1, "min_stance_s", min_stance_s);
  check(velocity_cutoff_hz >= 0, "velocity_cutoff_hz", velocity_cutoff_hz);
  check(sample_rate_hz > 0, "sample_rate_hz", sample_rate_hz);
  check(encoder_resolution >= 0, "encoder_resolution", encoder_resolution);
  check(encoder_velocity_std >= 0, "encoder_velocity_std", encoder_velocity_std);
  check(imu_angle_std >= 0, "imu_angle_std", imu_angle_std);
  check(gyro_std >= 0, "gyro_std", gyro_std);
}

RobotBodies bodies_from_sensors(const SensorSample& s) {
  RobotBodies b;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY();
  BodyState& torso = b[kPhysTorso];
  torso.R = s.imu_orientation.normalized().toRotationMatrix();
  torso.w = torso.R * s.imu_angular_velocity;
  const int femur[2] = {kPhysRightFemur, kPhysLeftFemur}, tibia[2] = {kPhysRightTibia, kPhysLeftTibia};
  for (int leg = 0; leg < 2; ++leg) {
    const double roll = s.joint_position(3 * leg), pitch = s.joint_position(3 * leg + 1), knee = s.joint_position(3 * leg + 2);
    BodyState& f = b[femur[leg]];
    BodyState& t = b[tibia[leg]];
    // femur = torso Rx(roll) Ry(pitch); tibia = femur Ry(knee) (docs/robot.md).
    f.R = torso.R * Eigen::AngleAxisd(roll, ex).toRotationMatrix() * Eigen::AngleAxisd(pitch, ey).toRotationMatrix();
    f.w = torso.w + torso.R * ex * s.joint_velocity(3 * leg) + f.R * ey * s.joint_velocity(3 * leg + 1);
    t.R = f.R * Eigen::AngleAxisd(knee, ey).toRotationMatrix();
    t.w = f.w + f.R * ey * s.joint_velocity(3 * leg + 2);
  }
  return b;
}

StateEstimator::StateEstimator(const BipedModel& model, const EstimatorConfig& config, Leg initial_stance)
    : model_(model), config_(config), stance_(initial_stance) {
  config_.validate();
}

void StateEstimator::reset(Leg stance) {
  stance_ = stance;
  step_index_ = 0;
  have_previous_ = false;
  swing_left_ground_ = false;
  samples_in_stance_ = 0;
}

Estimate StateEstimator::update(const SensorSample& s) {
  Estimate e;
  const bool finite = s.joint_position.allFinite() && s.joint_velocity.allFinite() && s.imu_angular_velocity.allFinite() &&
                      s.imu_orientation.coeffs().allFinite() && std::isfinite(s.foot_normal_force[0]) &&
                      std::isfinite(s.foot_normal_force[1]);
  if (!finite) {
    e.reason = "non-finite sensor value";
    e.stance = stance_;
    e.step_index = step_index_;
    return e;
  }
  if (std::abs(s.imu_orientation.norm() - 1) > 1e-3) {
    e.reason = "IMU orientation is not a unit quaternion";
    e.stance = stance_;
    e.step_index = step_index_;
    return e;
  }
  // Stance: the swing foot takes over when it reports contact above the force threshold, once it
  // has left the ground since the last switch (on frictional ground the trailing foot is still
  // loaded for a few samples after an impact) and the stance has lasted min_stance_s (on stiff
  // ground the trailing foot can bounce back within a few ms); the stance foot keeps stance
  // while the other foot stays below it (hysteresis).
  const int sw = stance_ == Leg::Right ? 1 : 0;
  if (!s.foot_contact[sw]) swing_left_ground_ = true;
  ++samples_in_stance_;
  const bool long_enough = samples_in_stance_ > config_.min_stance_s * config_.sample_rate_hz;
  if (swing_left_ground_ && long_enough && s.foot_contact[sw] && s.foot_normal_force[sw] >= config_.contact_force_on) {
    stance_ = other(stance_);
    ++step_index_;
    e.stance_switched = true;
    swing_left_ground_ = false;
    samples_in_stance_ = 0;
  }
  e.stance = stance_;
  e.step_index = step_index_;
  // q, qd in the frame of the stance tibia (the same construction as the plant's pivot).
  const RobotBodies b = bodies_from_sensors(s);
  StanceFrame f;
  f.stance = stance_;
  const Eigen::Vector3d y_tibia = b[stance_ == Leg::Right ? kPhysRightTibia : kPhysLeftTibia].R * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = y_tibia.cross(Eigen::Vector3d::UnitZ());
  f.heading = std::atan2(x.y(), x.x());
  e.state = state_from_bodies(f, b);
  // Optional low-pass on qd (reset at stance switch: the coordinates change meaning).
  if (config_.velocity_cutoff_hz > 0) {
    const double a = 1 - std::exp(-2 * M_PI * config_.velocity_cutoff_hz / config_.sample_rate_hz);
    if (!have_previous_ || e.stance_switched)
      qd_filtered_ = e.state.qd;
    else
      qd_filtered_ += a * (e.state.qd - qd_filtered_);
    e.state.qd = qd_filtered_;
  }
  have_previous_ = true;
  e.com = model_.com<double>(e.state.q);
  e.com_vel = model_.com_velocity<double>(e.state.q, e.state.qd);
  e.L = model_.angular_momentum<double>(e.state.q, e.state.qd);
  const double q_enc = config_.encoder_resolution / std::sqrt(12.0);
  for (int i = 0; i < kNumQ; ++i) {
    e.q_std(i) = i < 2 ? std::hypot(config_.imu_angle_std, 2 * q_enc) : q_enc;
    e.qd_std(i) = i < 2 ? std::hypot(config_.gyro_std, 2 * config_.encoder_velocity_std) : config_.encoder_velocity_std;
  }
  e.valid = true;
  return e;
}

RobotStateSample robot_state(const Estimate& e, std::uint64_t sensor_seq, std::int64_t stamp_ns) {
  RobotStateSample r;
  r.sensor_seq = sensor_seq;
  r.stamp_ns = stamp_ns;
  r.stance = e.stance;
  r.step_index = e.step_index;
  r.q = e.state.q;
  r.qd = e.state.qd;
  r.q_std = e.q_std;
  r.qd_std = e.qd_std;
  r.com = e.com;
  r.com_velocity = e.com_vel;
  r.angular_momentum = e.L;
  r.valid = e.valid;
  return r;
}

}  // namespace pivot
