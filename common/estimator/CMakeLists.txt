# State estimation from hardware sensors (no DDS, no ODE).
add_library(pivot_state_estimator src/state_estimator.cpp)
target_include_directories(pivot_state_estimator PUBLIC include)
target_link_libraries(pivot_state_estimator PUBLIC pivot_model)
