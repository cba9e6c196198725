# Commands to a running stack: pivot_simctl (SimControl: push, pause, resume, reset, clock).
add_executable(pivot_simctl pivot_simctl.cpp)
target_link_libraries(pivot_simctl PRIVATE pivot_sim_command pivot_dds_convert)
