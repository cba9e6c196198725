# The planner service (services/planner): RobotState -> GaitReference.
service:
  name: planner
  domain: 0
  status_period_s: 0.5
  delivery: listener          # listener | waitset: inputs handled in Cyclone's receive thread or this service's loop ($PIVOT_DELIVERY)
  cpus: "1"                   # the controller chain's core (docs/performance.md; $PIVOT_PLACEMENT=off: no placement)
  fifo_priority: 70           # SCHED_FIFO where permitted, else logged and skipped (0: normal scheduler)
  lock_memory: true           # mlockall where permitted
robot: robot.yaml
controller: controller.yaml   # its gait section (parameters changeable at run time)
