# The Pivot stack: started in this order, each waited for until it is ready: `ready: status`
# (the default) is its first ServiceStatus heartbeat in a ready/running state; a text instead
# waits for that text in its log (for a program that publishes no ServiceStatus).
# ${clock} is replaced by `pivot up --clock`, ${engine} by `pivot up --plant ode|model`, ${build}
# by the build folder; a `role: plant` service runs for the `engines` it lists (default ode, model);
# services with `role: plant` are left out by `pivot up --plant none` (an external plant,
# e.g. a hardware driver, is expected then); services of a `lane` other than the primary's
# run only with --standby (a second controller lane: $PIVOT_LANE names it, its services are
# "<name>-<lane>" on lane topics; `cpus` places it, $PIVOT_CPUS; docs/operations.md);
# a `role: composed` one runs only with --compose, in place of the services it lists as its
# `components` (one heartbeat each: ready when all are, hung when any falls silent);
# `standby_env` is environment a service gets only with --standby.
restart:
  policy: on-failure        # always | on-failure | never; a hung service (below) counts as failed
  max_restarts: 5           # per service within window_s, then the supervisor gives up and stops the stack
  window_s: 60.0            # the restart budget is counted over this sliding window
  backoff_s: 0.5            # delay before a restart, doubled after each one within the window
  backoff_max_s: 8.0
ready_timeout_s: 15         # no ready heartbeat this long after a start: killed, a failed start
liveness_timeout_s: 2.0     # a ready service silent on ServiceStatus this long is hung: killed and restarted
services:
  - name: estimator
    command: [pivot_estimator, --config, estimator.yaml]
    ready: status
  - name: planner
    command: [pivot_planner, --config, planner.yaml]
    ready: status
  - name: mpc
    command: [pivot_mpc, --config, mpc.yaml]
    ready: status
  # pivot up --compose: the three above as components of one process (docs/performance.md)
  - name: chain
    role: composed
    components: [estimator, planner, mpc]
    command: [pivot_chain]
    ready: status
  # Hot standby (pivot up --standby): a second controller lane on the other core, the same
  # stages on SensorState, its own RobotState_b, GaitReference_b; both lanes answer every
  # sample and the plant obeys one (pivot::SourceArbitration), the other taking over in the
  # tick the owner misses.
  - name: estimator-b
    lane: b
    cpus: "1"
    command: [pivot_estimator, --config, estimator.yaml]
    ready: status
  - name: planner-b
    lane: b
    cpus: "1"
    command: [pivot_planner, --config, planner.yaml]
    ready: status
  - name: mpc-b
    lane: b
    cpus: "1"
    command: [pivot_mpc, --config, mpc.yaml]
    ready: status
  - name: chain-b
    lane: b
    cpus: "1"
    role: composed
    components: [estimator-b, planner-b, mpc-b]
    command: [pivot_chain]
    ready: status
  - name: plant
    role: plant
    command: [pivot_plant, --clock, "${clock}", --engine, "${engine}"]
    ready: status
    # With --standby the plant's ticks and intake must not stall with either core: a backup
    # tick on core 1 serves a tick core 0 has not started in time, and a second intake (a relay
    # process with its own DDS receive threads on core 1, plant.yaml backup_tick.second_intake)
    # brings lane b's answers to it; the plant's own receive threads then stay on core 0, so a
    # stall of core 1 holds lane a's answers no more (pivot fault core0 stall; docs/operations.md
    # "A receive path per core"). PIVOT_RECEIVE_CPUS applies with PIVOT_SECOND_INTAKE=off.
    standby_env: {PIVOT_BACKUP_TICK: "1", PIVOT_RECEIVE_CPUS: "0,1"}
  # pivot up --plant mujoco: the MuJoCo plant (services/mujoco_plant), the same name and identity;
  # its model is the MJCF the build generates from the configs (deploy/pivot mjcf).
  - name: plant
    role: plant
    engines: [mujoco]
    command: [pivot_mujoco_plant, --clock, "${clock}", --model, "${build}/share/pivot_biped.xml"]
    ready: status
