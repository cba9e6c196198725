contact: frictional         # frictional (feet in unilateral Coulomb contact, docs/robot.md) | pinned (the paper's pivot: any force, no slip)
foot_radius: 0.02           # frictional: the foot sphere [m]
patch_radius: 0.1           # frictional: torsional friction mu (2/3) patch_radius F_n; 0.03 cannot hold the turn after an impact
contact_stiffness: 1.0e6    # frictional: ground spring [N/m]
contact_damping: 2.0e4      # frictional: ground damper [N s/m]
touchdown_force: 30.0       # frictional: the lifted swing foot loaded above this is the impact [N]
physics_rate_hz: 1000       # physics step and sensor rate
impact_substep_s: 1.0e-5    # ODE step that resolves the inelastic impact impulse
friction_coefficient: 0.7
lift_height: 0.005
scuff_depth: 0.01
min_torso_height: 0.45
exact_impact_time: true     # impact at the instant the swing foot reaches the ground (secant re-stepping)
erp: 0.2
cfm: 1.0e-10
noise:                      # all zero: sensor noise off
  encoder_resolution: 0.0   # e.g. 2*pi/2^17 for a 17-bit encoder
  encoder_velocity_std: 0.0
  gyro_std: 0.0
  gyro_bias: 0.0
  accel_std: 0.0
  accel_bias: 0.0
  torque_std: 0.0
  orientation_std: 0.0      # the IMU orientation's (AHRS) noise per sample [rad]
  orientation_bias: 0.0     # a constant tilt about the torso's x and y axes [rad]
  seed: 1
