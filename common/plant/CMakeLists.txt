# The ODE plant: the biped as ODE bodies and joints (no DDS).
add_library(pivot_ode_plant src/plant_config.cpp src/plant.cpp src/ode_plant.cpp src/model_plant.cpp src/command_arbiter.cpp src/ground_truth.cpp src/sim_control.cpp)
target_include_directories(pivot_ode_plant PUBLIC include)
target_link_libraries(pivot_ode_plant PUBLIC pivot_model PRIVATE PkgConfig::ODE)
