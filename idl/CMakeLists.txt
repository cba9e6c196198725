# Typed messages of the whole stack (docs/messages.md). Type information stays in the
# generated code (no NO_TYPE_INFO) so DDS tools can discover the types.
idlc_generate(TARGET pivot_msgs
  FILES
    Common.idl SensorState.idl JointCommand.idl GroundTruth.idl SimControl.idl
    ServiceStatus.idl RobotState.idl GaitReference.idl MpcDiagnostics.idl EStop.idl
  WARNINGS no-implicit-extensibility)
