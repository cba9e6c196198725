# The MPC service (services/mpc): RobotState + GaitReference -> JointCommand, MpcDiagnostics.
service:
  name: mpc
  domain: 0
  status_period_s: 0.5
  delivery: listener          # listener | waitset: inputs handled in Cyclone's receive thread or this service's loop ($PIVOT_DELIVERY)
  cpus: "0"                   # the critical path's core, with the plant and the estimator (docs/performance.md; $PIVOT_PLACEMENT=off: none)
  fifo_priority: 84           # the last stage of the chain, highest (plant 80 < estimator 82 < MPC 84); SCHED_FIFO where permitted
  lock_memory: true           # mlockall where permitted
robot: robot.yaml
controller: controller.yaml   # mpc section, QP rate, contact constraints
reference_timeout_s: 0.5      # a state without its GaitReference this long gets a damping command (in real time
                              # the plant's 20 ms command watchdog acts first; lockstep must not time out under load)
damping_gain: 10.0            # of the safe damping command [N m s/rad]
async_qp: false               # true for real time: closed form at once, Ipopt in a worker thread
ownership_strength: 10        # declared on JointCommand, and ignored: the plant ranks a writer by its partition (docs/security.md)
liveliness_lease_s: 0.02      # the command writer's liveliness lease, asserted by each command (manual by topic): an MPC that
                              #   has written nothing this long is not alive to DDS tools; the plant decides by the answers
reference_pairing: step_start  # the planner off the critical path, the same math (docs/performance.md):
                               # same_sample | step_start | previous_sample ($PIVOT_REFERENCE_PAIRING overrides)
impact_anticipation_s: 0.005  # a state whose swing foot reaches the ground within this long: the command also carries the
                              # answer to the impact's sample, which the plant applies if the impact comes first (0: off)
