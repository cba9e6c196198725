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
    subscribe: [JointCommand, SimControl]
  estimator:
    publish: [RobotState, ServiceStatus]
    subscribe: [SensorState]
  planner:
    publish: [GaitReference, ServiceStatus]
    subscribe: [RobotState, GaitParametersCommand]
  mpc:
    publish: [JointCommand, MpcDiagnostics, ServiceStatus]
    subscribe: [RobotState, GaitReference]
  mpc-standby:
    publish: [JointCommand, MpcDiagnostics, ServiceStatus]
    subscribe: [RobotState, GaitReference]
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
    publish: [SimControl, GaitParametersCommand]
    subscribe: ["*"]
