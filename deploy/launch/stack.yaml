# The Pivot stack: started in this order, each waited for until its log shows `ready`.
# ${clock} is replaced by `pivot up --clock`, ${engine} by `pivot up --plant ode|model`;
# services with `role: plant` are left out by `pivot up --plant none` (an external plant,
# e.g. a hardware driver, is expected then); `role: standby` ones run only with --standby.
restart:
  policy: on-failure        # always | on-failure | never
  max_restarts: 5           # per service, then the supervisor gives up and stops the stack
  backoff_s: 0.5            # delay before a restart, doubled after each one
  backoff_max_s: 8.0
ready_timeout_s: 15
services:
  - name: estimator
    command: [pivot_estimator, --config, estimator.yaml]
    ready: "running on domain"
  - name: planner
    command: [pivot_planner, --config, planner.yaml]
    ready: "running on domain"
  - name: mpc
    command: [pivot_mpc, --config, mpc.yaml]
    ready: "running on domain"
  # Hot standby (pivot up --standby): a second MPC on the same inputs; JointCommand is
  # EXCLUSIVE, it writes with a lower ownership strength and takes over when the primary dies.
  - name: mpc-standby
    role: standby
    command: [pivot_mpc, --config, mpc_standby.yaml]
    ready: "running on domain"
  - name: plant
    role: plant
    command: [pivot_plant, --clock, "${clock}", --engine, "${engine}"]
    ready: "running:"
