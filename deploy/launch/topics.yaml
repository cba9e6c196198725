# The topic graph: which identity publishes and which subscribes each topic. This file is the
# one declaration the DDS Security permissions are derived from (`pivot keys init` signs one
# permissions document per identity from it); docs/architecture.md's table is checked against
# it (Docs.TopicGraphMatchesArchitecture). An identity may create a writer or reader only on
# the topics listed for it; `*` means every topic.
#
# An entry "Topic@partition" grants the topic in that DDS partition only: authority bound to
# identities (docs/security.md, "Authority"; pivot/dds/authority.hpp). JointCommand@primary is
# the primary lane's controller, JointCommand@standby a standby lane's: the plant ranks a writer
# by its partition, never by a strength it declares. ServiceStatus@NAME is the heartbeat of
# service NAME: the supervisor accepts a heartbeat named NAME only from that partition. A bare
# publish entry is the default partition; a bare subscribe entry reads every partition.
#
# Identities of stack.yaml's services carry the service's name; a composed process (`chain`,
# pivot up --compose) holds its components' grants. `tap` only reads; `operator` is a person at
# a console: it may command the simulation and the gait.
identities:
  plant:
    publish: [SensorState, SensorState_b, GroundTruth, ServiceStatus@plant]
    subscribe: [JointCommand, SimControl, EStop]
  estimator:
    publish: [RobotState, ServiceStatus@estimator]
    subscribe: [SensorState]
  planner:
    publish: [GaitReference, ServiceStatus@planner]
    subscribe: [RobotState, GaitParametersCommand]
  mpc:
    publish: [JointCommand@primary, MpcDiagnostics, ServiceStatus@mpc]
    subscribe: [RobotState, GaitReference]
  estimator-b:                # the standby lane (pivot up --standby): the same stages on lane b's topics (SensorState_b: the
                              # plant's copy of each sample for lane b)
    publish: [RobotState_b, ServiceStatus@estimator-b]
    subscribe: [SensorState_b]
  planner-b:
    publish: [GaitReference_b, ServiceStatus@planner-b]
    subscribe: [RobotState_b, GaitParametersCommand]
  mpc-b:
    publish: [JointCommand@standby, MpcDiagnostics_b, ServiceStatus@mpc-b]
    subscribe: [RobotState_b, GaitReference_b]
  chain:                      # pivot up --compose: estimator, planner and mpc in one process, one heartbeat each
    publish: [RobotState, GaitReference, JointCommand@primary, MpcDiagnostics, ServiceStatus@estimator, ServiceStatus@planner,
              ServiceStatus@mpc]
    subscribe: [SensorState, RobotState, GaitReference, GaitParametersCommand]
  chain-b:
    publish: [RobotState_b, GaitReference_b, JointCommand@standby, MpcDiagnostics_b, ServiceStatus@estimator-b,
              ServiceStatus@planner-b, ServiceStatus@mpc-b]
    subscribe: [SensorState_b, RobotState_b, GaitReference_b, GaitParametersCommand]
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
