# One-process wiring of plant and controller (pivot_sim, Poincare analysis, walking tests), the
# run statistics and the run folder (summary.json, steps.csv) both wirings write.
add_library(pivot_walking_sim src/walking_simulation.cpp src/run_statistics.cpp src/run_folder.cpp src/robustness.cpp src/scheduled_push.cpp)
target_include_directories(pivot_walking_sim PUBLIC include)
target_link_libraries(pivot_walking_sim PUBLIC pivot_controller pivot_state_estimator pivot_ode_plant pivot_latency nlohmann_json::nlohmann_json)
