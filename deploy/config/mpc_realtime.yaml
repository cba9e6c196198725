# The MPC service (services/mpc): RobotState + GaitReference -> JointCommand, MpcDiagnostics.
service:
  name: mpc
  domain: 0
  status_period_s: 0.5
robot: robot.yaml
controller: controller.yaml   # mpc section, QP rate, contact constraints
reference_timeout_s: 0.5      # a state without its GaitReference this long gets a damping command (in real time
                              # the plant's 20 ms command watchdog acts first; lockstep must not time out under load)
damping_gain: 10.0            # of the safe damping command [N m s/rad]
async_qp: false               # the QP (first_step bounds) takes microseconds: no worker thread needed
