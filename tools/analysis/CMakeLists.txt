# Analysis tools: pivot_sim, pivot_poincare, pivot_bench wire the libraries in one process
# without DDS; pivot_ddsping measures the DDS floor.
add_executable(pivot_sim pivot_sim.cpp)
target_link_libraries(pivot_sim PRIVATE pivot_cli pivot_walking_sim pivot_initial_state_config pivot_plant_config pivot_controller_config pivot_estimator_config pivot_log)
add_executable(pivot_poincare pivot_poincare.cpp)
target_link_libraries(pivot_poincare PRIVATE pivot_cli pivot_walking_sim pivot_initial_state_config pivot_plant_config pivot_controller_config pivot_log)
add_executable(pivot_bench pivot_bench.cpp)
target_link_libraries(pivot_bench PRIVATE pivot_cli pivot_walking_sim pivot_initial_state_config pivot_plant_config pivot_controller_config pivot_log)
# The bare DDS round trip (ping/pong of SensorState samples): the floor under the stack latency.
add_executable(pivot_ddsping pivot_ddsping.cpp)
target_link_libraries(pivot_ddsping PRIVATE pivot_cli pivot_dds)
# The tick table of a walk from its MCAP recording (pivot plot's input).
add_executable(pivot_table pivot_table.cpp)
target_link_libraries(pivot_table PRIVATE pivot_cli pivot_dds_records pivot_tap_core pivot_robot_config pivot_log)
# The machine's floor under deadline misses: core taken away from a spinning thread, 1 kHz timer lateness.
add_executable(pivot_jitter pivot_jitter.cpp)
target_link_libraries(pivot_jitter PRIVATE pivot_cli pivot_realtime pivot_latency)
# Push envelope and plant-only model-error tolerances by bisection, in forked workers (pivot robustness).
add_executable(pivot_robustness pivot_robustness.cpp)
target_link_libraries(pivot_robustness PRIVATE pivot_cli pivot_walking_sim pivot_initial_state_config pivot_plant_config pivot_controller_config pivot_log)
