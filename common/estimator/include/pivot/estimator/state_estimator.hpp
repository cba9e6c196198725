#pragma once
// State estimation from hardware sensors only (never ground truth): the stance leg from the
// foot contacts (with force hysteresis) and the step index; the paper's q1, q2 from the torso
// IMU orientation and the joint encoders through the kinematics; qd from the encoder rates and
// the gyro (optionally low-pass filtered); relabeling at stance switch through the stance
// frame of the new stance tibia; COM, its velocity and L about the pivot from the model.
#include <string>

#include "pivot/model/robot_state.hpp"
#include "pivot/model/body_states.hpp"
#include "pivot/model/sensor_sample.hpp"

namespace pivot {

struct EstimatorConfig {
  double contact_force_on = 30;   // the swing foot becomes the stance foot above this force [N]
  double min_stance_s = 0.12;     // ... once the stance has lasted this long (a trailing foot bouncing after an impact is no step) [s]
  double velocity_cutoff_hz = 0;  // first-order low-pass on qd; 0: off
  double sample_rate_hz = 1000;
  // Sensor quality for the reported standard deviations.
  double encoder_resolution = 0;  // [rad]
  double encoder_velocity_std = 0;
  double imu_angle_std = 0;  // [rad]
  double gyro_std = 0;       // [rad/s]
  void validate() const;
};

struct Estimate {
  bool valid = false;
  std::string reason;  // why not valid
  Leg stance = Leg::Right;
  unsigned step_index = 0;
  bool stance_switched = false;  // this sample started a new step
  CanonicalState state;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // stance frame
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d L = Eigen::Vector3d::Zero();  // about the pivot, stance frame
  Eigen::Matrix<double, kNumQ, 1> q_std = Eigen::Matrix<double, kNumQ, 1>::Zero();
  Eigen::Matrix<double, kNumQ, 1> qd_std = Eigen::Matrix<double, kNumQ, 1>::Zero();
};

// The estimate as the RobotState the estimator publishes for sensor sample `sensor_seq`.
RobotStateSample robot_state(const Estimate& e, std::uint64_t sensor_seq, std::int64_t stamp_ns);

class StateEstimator {
 public:
  StateEstimator(const BipedModel& model, const EstimatorConfig& config, Leg initial_stance);
  Estimate update(const SensorSample& s);
  void reset(Leg stance);

 private:
  const BipedModel& model_;
  EstimatorConfig config_;
  Leg stance_;
  unsigned step_index_ = 0;
  unsigned samples_in_stance_ = 0;
  bool have_previous_ = false;
  bool swing_left_ground_ = false;  // the swing foot has reported no contact since the last switch
  Eigen::VectorXd qd_filtered_;
};

// World orientations and angular velocities of the five links from the IMU and the encoders
// (positions are not needed for q, qd and are left at zero).
RobotBodies bodies_from_sensors(const SensorSample& s);

}  // namespace pivot
