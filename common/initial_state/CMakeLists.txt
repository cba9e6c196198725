# Initial states that realise a desired post-impact state (Ipopt + AutoDiff over the model).
add_library(pivot_initial_state src/initial_state.cpp)
target_include_directories(pivot_initial_state PUBLIC include)
target_link_libraries(pivot_initial_state PUBLIC pivot_model PRIVATE PkgConfig::IPOPT)
# initial_states.yaml, beside the solver.
add_library(pivot_initial_state_config src/initial_states_config.cpp)
target_link_libraries(pivot_initial_state_config PUBLIC pivot_initial_state pivot_robot_config pivot_yaml)
