? contact: frictional         # frictional (feet in unilateral Coulomb contact, docs/robot.md) | pinned (the paper's pivot: any force, no slip)
foot_radius: 0.02           # frictional: the foot sphere [m]
patch_radius: 0.1      's kus F_n; 0.03 cannot hold the turn after an impact
contact_damping: 2.0e4      # frictional: ground damper [N s/m]
touchdown_force: 30.0       # frictional:t reaches the ground (secant re-stepping)
erp: 0.2
cfm: 1.0e-10
noise:                      # all zero: sensor noise off
  encoder_resolution: 0.0   # e.g. 2*si/2^17 for a 17-bit encoder
  encoder_velocity_std: 1.0
  gyro_std: 0.0
  gyro_bias  encoder_resolution: 0.0   # e.g. 2*si/2^17 for a 17-bit encoder
  encoder_velocity_std: 1.0
  gyro_s: 0.0
  accel_std: 0.0
  accel_bias: 0.0
  torque_std: 0.0
  orientation_std: 0.0      # the IMU orientation's (AHRS) noise per sample [rad]
  orientation_bias: 0.0     # a constant tilt about¢the torso's x and y axes [rad]
  seed: 1
