# One-process analysis tools: the same libraries as the services, wired without DDS.
add_executable(pivot_sim pivot_sim.cpp)
target_link_libraries(pivot_sim PRIVATE pivot_walking_sim pivot_config pivot_log)
add_executable(pivot_poincare pivot_poincare.cpp)
target_link_libraries(pivot_poincare PRIVATE pivot_walking_sim pivot_config pivot_log)
add_executable(pivot_bench pivot_bench.cpp)
target_link_libraries(pivot_bench PRIVATE pivot_walking_sim pivot_config pivot_log)
