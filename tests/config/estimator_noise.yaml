# The estimator for a plant with sensor noise (tests/stack/stack_test.cpp).
service:
  name: estimator
  domain: 0
  status_period_s: 0.5
robot: robot.yaml
estimator:
  contact_force_on: 30.0      # the swing foot takes stance above this normal force [N]
  velocity_cutoff_hz: 200.0
  sample_rate_hz: 1000.0
  encoder_resolution: 4.79e-5
  encoder_velocity_std: 0.02
  imu_angle_std: 0.0
  gyro_std: 0.01
