# The estimator service (services/estimator): SensorState -> RobotState.
service:
  name: estimator
  domain: 0
  status_period_s: 0.5
  delivery: listener          # listener | waitset: inputs handled in Cyclone's receive thread or this service's loop ($PIVOT_DELIVERY)
  cpus: "0"                   # the critical path's core, with the plant and the MPC (docs/performance.md; $PIVOT_PLACEMENT=off: none)
  fifo_priority: 82           # below the MPC, which it feeds, and the plant (88), which preempts the chain for its tick; a sample runs down the
                              #   chain on one core with no wake-up from idle; SCHED_FIFO where permitted, else logged and skipped
  lock_memory: true           # mlockall where permitted
robot: robot.yaml
estimator:
  contact_force_on: 30.0      # the swing foot takes stance above this normal force [N]
  min_stance_s: 0.12          # ... once the stance has lasted this long: a trailing foot bouncing back after an impact is no step
                              #   (after a 5 cm step down on MuJoCo the trailing foot came back onto the upper level 57-60 ms in; steps last 0.3-0.6 s)
  velocity_cutoff_hz: 0.0     # low-pass on qd; 0: off (use e.g. 200 with sensor noise on)
  sample_rate_hz: 1000.0
  encoder_resolution: 0.0     # sensor quality, for RobotState.q_std / qd_std
  encoder_velocity_std: 0.0
  imu_angle_std: 0.0
  gyro_std: 0.0
