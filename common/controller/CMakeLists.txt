# The walking controller of Secs. III-IV (no DDS): LIP, momentum transfer, gait planner,
# outputs and Lie derivatives, feedback linearization, MPC.
add_library(pivot_controller src/gait_planner.cpp src/gait_speed.cpp src/gait_command_line.cpp src/outputs.cpp src/mpc.cpp src/walking_controller.cpp src/impact_anticipation.cpp
                             src/mpc_responder.cpp)
target_include_directories(pivot_controller PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(pivot_controller PUBLIC pivot_model pivot_stream Threads::Threads PRIVATE PkgConfig::IPOPT)
# controller.yaml and the MPC service's file (mpc.yaml), beside the controller.
add_library(pivot_controller_config src/controller_config_loader.cpp src/gait_parameters_loader.cpp src/mpc_service_config.cpp)
target_link_libraries(pivot_controller_config PUBLIC pivot_controller pivot_robot_config pivot_yaml)
