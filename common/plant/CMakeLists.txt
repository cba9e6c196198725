# The ODE plant: the biped as ODE bodies and joints (no DDS).
add_library(pivot_ode_plant src/plant_config.cpp src/plant.cpp src/ode_plant.cpp src/model_plant.cpp src/command_arbiter.cpp src/ground_truth.cpp src/sim_control.cpp src/ode_ground.cpp)
target_include_directories(pivot_ode_plant PUBLIC include)
target_link_libraries(pivot_ode_plant PUBLIC pivot_model pivot_terrain PRIVATE PkgConfig::ODE)
# plant.yaml (physics section and the plant service's own settings), beside the plant.
add_library(pivot_plant_config src/plant_config_loader.cpp src/plant_service_config.cpp)
target_link_libraries(pivot_plant_config PUBLIC pivot_ode_plant pivot_robot_config pivot_yaml)
# The plant stage without transport (arbiter + SimControl + plant, real time or lockstep) and
# its clock and threads (PlantTickServer).
add_library(pivot_plant_stage src/plant_stage.cpp src/plant_tick_server.cpp src/command_ring.cpp src/relay_keeper.cpp)
find_package(Threads REQUIRED)
target_link_libraries(pivot_plant_stage PUBLIC pivot_plant_config pivot_log pivot_realtime Threads::Threads)
# What a SimControl command line means (pivot push / pause / resume / reset / clock); no ODE.
add_library(pivot_sim_command src/sim_command_line.cpp)
target_include_directories(pivot_sim_command PUBLIC include)
target_link_libraries(pivot_sim_command PUBLIC pivot_model pivot_terrain)
