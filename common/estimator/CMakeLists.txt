# State estimation from hardware sensors (no DDS, no ODE).
add_library(pivot_estimator src/state_estimator.cpp)
target_include_directories(pivot_estimator PUBLIC include)
target_link_libraries(pivot_estimator PUBLIC pivot_model)
