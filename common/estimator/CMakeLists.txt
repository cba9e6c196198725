# State estimation from hardware sensors (no DDS, no ODE).
add_library(pivot_state_estimator src/state_estimator.cpp)
target_include_directories(pivot_state_estimator PUBLIC include)
target_link_libraries(pivot_state_estimator PUBLIC pivot_model)
# Its configuration section (YAML), beside it.
add_library(pivot_estimator_config src/estimator_config.cpp)
target_link_libraries(pivot_estimator_config PUBLIC pivot_state_estimator pivot_yaml)
