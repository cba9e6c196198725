# The planner service (services/planner): RobotState -> GaitReference.
service:
  name: planner
  domain: 0
  status_period_s: 0.5
  delivery: listener          # listener | waitset: inputs handled in Cyclone's receive thread or this service's loop ($PIVOT_DELIVERY)
  cpus: "0"                   # beside the plant, off the critical path (reference_pairing: step_start); $PIVOT_PLACEMENT=off: none
  fifo_priority: 50           # below the plant and the chain: it runs when they are done (off the critical path)
  lock_memory: true           # mlockall where permitted
robot: robot.yaml
controller: controller.yaml   # its gait section (parameters changeable at run time)
