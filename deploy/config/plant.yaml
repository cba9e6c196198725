# The plant service (services/plant). Paths are relative to this directory unless absolute.
service:
  name: plant
  domain: 0                   # DDS domain; $PIVOT_DOMAIN overrides
  status_period_s: 0.5        # ServiceStatus heartbeat period
  delivery: listener          # lockstep: the answering JointCommand steps the plant in the receive thread ($PIVOT_DELIVERY)
  cpus: "0"                   # the critical path's core, with lane a's chain ($PIVOT_PLACEMENT=off: none)
  fifo_priority: 88           # SCHED_FIFO where permitted, else logged and skipped; above every stage (estimator 82,
                              #   MPC 84): a stage misbehaving on this core (restarting, catching up after a stop, a dying
                              #   process freeing its locked memory) never delays a tick; the chain runs once the tick
                              #   has written its sample and slept
  receive_fifo_priority: 90   # DDS receive threads above the chain and the tick: the answering JointCommand is
                              #   taken the moment it arrives
  lock_memory: true           # mlockall where permitted
  idle_poll_cpus: ""          # e.g. "0,1": keep these cores out of their idle halt (a VM's slow wake-up; costs
                              #   the cores at 100 %; pivot/realtime/idle_poller.hpp; $PIVOT_IDLE_POLL overrides)
backup_tick:                  # real time: a second plant thread serves a tick its own core has not started in time
  cpu: -1                     #   its core, e.g. 1 (-1: none; $PIVOT_BACKUP_TICK=off|CPU); at the plant's fifo_priority.
                              #   Off by default: it cuts the misses to the two-core floor, but a tick served while
                              #   core 0 (the chain's) is stalled goes out on a held command (docs/performance.md 4c)
  grace_s: 0.0009             #   how long after the due time it takes the tick: a tick done more than 2 ms after it was due
                              #   is a deadline miss; a shorter grace takes ticks the chain (on core 0, above the plant)
                              #   would have answered in time, and turns them into late commands
  second_intake: lanes        #   with a backup: JointCommand also through a relay process on its core (pivot_command_relay,
                              #   its own DDS receive threads there, into a shared-memory ring): a tick the backup serves
                              #   while core 0 and the plant's own receive threads are stalled still has lane b's answers,
                              #   and a stall of core 1 with the plant's receive threads no longer holds lane a's.
                              #   lanes: the plant's own receive threads take lane a's answers only, the relay lane b's
                              #   (each lane's on its own core; neither lane's traffic slows the other's intake); all: both
                              #   intakes take both lanes; off: none (docs/operations.md "A receive path per core";
                              #   $PIVOT_SECOND_INTAKE=lanes|all|off)
  second_intake_records: 1024 #   the ring's capacity (a full ring drops and counts)
  lane_b_sensors: paced        #   with a backup: lane b's copy of each sensor sample (SensorState_b) written by a plant thread
                              #   on its core, which looks for it when it is due, so the tick sends lane a's SensorState and
                              #   goes on without waking anyone; woken: that thread woken by the tick for each sample (a system
                              #   call and an interrupt on core 0); tick: the tick writes both (docs/operations.md "A receive
                              #   path per core"; $PIVOT_LANE_B_SENSORS=paced|woken|tick)
robot: robot.yaml
initial_states: initial_states.yaml
terrain: terrain.yaml         # the ground (slopes, steps, rough ground, friction patches); the controller never reads it
initial_state: walking
clock: realtime               # realtime | lockstep
command_timeout_s: 0.02       # realtime: no fresh command for this long -> damping
damping_gain: 10.0            # damping torque -k * joint velocity [N m s/rad]
max_damping_gain: 200.0       # a JointCommand asking for more damping than this is refused
reject_factor: 4.0            # |torque| > reject_factor * torque_limit: command rejected as garbage
command_writers:              # JointCommand is read SHARED in the partitions 'primary' and 'standby'; the plant picks the owner
                              #   itself (pivot::SourceArbitration), ranking a writer by its partition (granted to identities, docs/security.md)
  late_samples: 2             # an owner more than 2 samples behind the one due hands over to a standby that is not (0: at
                              #   the first sample late; measured 2026-12-18: 0 gave 37-58 switches in 30 s and jumps to 63 N m,
                              #   2 gives 11-21 and at most 16 N m, for twice the late command ticks; docs/operations.md)
  rejoin_samples: 20          # good answers in a row before a standby may take over (a lane that just failed proves itself first)
  return_samples: 20          # the primary, back and proven, takes the role back within this many samples of an impact
lockstep_resend_s: 0.05       # lockstep: re-publish the sensor sample if unanswered this long
stance_grace_s: 0.0009        # real time: the first tick after an impact waits up to this long for the answer to the
                              #   impact's sample (its plan starts there) before damping; a driver holds the old torque as long
impact_anticipation:          # real time, when no answer for a new stance has come by its first tick (after the grace):
  samples: 5                  #   the impact answer a command anticipated from one of this many samples before the impact
  ticks: 10                   #   drives at most this many ticks of the stance, instead of damping (0 samples: off)
sim_control:
  max_per_tick: 8             # SimControl samples handled per physics tick (a flood cannot stall the loop)
  max_push_duration_s: 10.0
  max_push_force_n: 5000.0
  max_push_impulse_ns: 200.0  # |F| x duration; a longer or stronger push is refused (the push envelope is ~40 N s)
physics:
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
