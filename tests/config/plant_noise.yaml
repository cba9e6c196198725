# The plant with sensor noise on (tests/stack/stack_test.cpp).
service:
  name: plant
  domain: 0                   # DDS domain; $PIVOT_DOMAIN overrides
  status_period_s: 0.5        # ServiceStatus heartbeat period
robot: ../../deploy/config/robot.yaml
initial_states: ../../deploy/config/initial_states.yaml
initial_state: walking
clock: realtime               # realtime | lockstep
command_timeout_s: 0.02       # realtime: no fresh command for this long -> damping
damping_gain: 10.0            # damping torque -k * joint velocity [N m s/rad]
reject_factor: 4.0            # |torque| > reject_factor * torque_limit: command rejected as garbage
lockstep_resend_s: 0.05       # lockstep: re-publish the sensor sample if unanswered this long
physics:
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
    encoder_resolution: 4.79e-5  # 17-bit encoders
    encoder_velocity_std: 0.02
    gyro_std: 0.01
    gyro_bias: 0.002
    accel_std: 0.05
    accel_bias: 0.0
    torque_std: 0.0
    seed: 1
