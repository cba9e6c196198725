# The topic graph: which identity publishes and which subscribes each topic. This file is the
# one declaration the DDS Security permissions are derived from (`pivot keys init` signs one
# permissions document per identity from it); docs/architecture.md's table is checked against
# it (Docs.TopicGraphMatchesArchitecture). An identity may create a writer or reader only on
# the topics listed for it; `*` means every topic.
#
# Identities of stack.yaml's services carry the service's name. `tap` only reads; `operator`
# is a person at a console: it may command the simulation and the gait.
identities:
  plant:
    publish: [SensorState, GroundTruth, ServiceStatus]
    subscribe: [JointCommand, SimControl, EStop]
  estimator:
    publish: [RobotState, ServiceStatus]
    subscribe: [SensorState]
  planner:
    publish: [GaitReference, ServiceStatus]
    subscribe: [RobotState, GaitParametersCommand]
  mpc:
    publish: [JointCommand, MpcDiagnostics, ServiceStatus]
    subscribe: [RobotState, GaitReference]
  estimator-b:                # the standby lane (pivot up --standby): the same stages on lane b's topics
    publish: [RobotState_b, ServiceStatus]
    subscribe: [SensorState]
  planner-b:
    publish: [GaitReference_b, ServiceStatus]
    subscribe: [RobotState_b, GaitParametersCommand]
  mpc-b:
    publish: [JointCommand, MpcDiagnostics_b, ServiceStatus]
    subscribe: [RobotState_b, GaitReference_b]
  monitor:
    publish: []
    subscribe: [GroundTruth, GaitReference, MpcDiagnostics, SensorState, RobotState, JointCommand, ServiceStatus]
  supervisor:
    publish: []
    subscribe: [ServiceStatus]
  tap:
    publish: []
    subscribe: ["*"]
  bridge:                     # pivot bridge / pivot view --secure: reads everything, writes nothing
    publish: []
    subscribe: ["*"]
  operator:
    publish: [SimControl, GaitParametersCommand, EStop]
    subscribe: ["*"]
