# The planner service (services/planner): RobotState -> GaitReference.
service:
  name: planner
  domain: 0
  status_period_s: 0.5
robot: robot.yaml
controller: controller.yaml   # its gait section (parameters changeable at run time)
