# Commands to a running stack: pivot_simctl (SimControl: push, pause, resume, reset, clock).
add_executable(pivot_simctl pivot_simctl.cpp)
target_link_libraries(pivot_simctl PRIVATE pivot_sim_command pivot_dds_convert)
# pivot gait: GaitParametersCommand with the parameters in force changed (--speed V, ...).
add_executable(pivot_gaitctl pivot_gaitctl.cpp)
target_link_libraries(pivot_gaitctl PRIVATE pivot_dds_convert pivot_controller pivot_robot_config)
# pivot estop: the operator's latched emergency stop (EStop), and its release.
add_executable(pivot_estop pivot_estop.cpp)
target_link_libraries(pivot_estop PRIVATE pivot_dds_convert)
