# The robot model: kinematics, dynamics, impact map (Eigen only; no DDS, no ODE).
add_library(pivot_model
  src/robot_parameters.cpp src/robot_scaling.cpp src/biped_model.cpp src/body_states.cpp src/joint_map.cpp src/impact_map.cpp)
target_include_directories(pivot_model PUBLIC include)
target_link_libraries(pivot_model PUBLIC Eigen3::Eigen)
# robot.yaml, beside the model (YAML only).
add_library(pivot_robot_config src/robot_parameters_config.cpp)
target_link_libraries(pivot_robot_config PUBLIC pivot_model pivot_yaml)
