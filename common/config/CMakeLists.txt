# Strict YAML reading (YamlReader, ConfigError, resolve_config): yaml-cpp only.
add_library(pivot_yaml src/yaml_reader.cpp)
target_include_directories(pivot_yaml PUBLIC include)
target_link_libraries(pivot_yaml PUBLIC yaml-cpp Eigen3::Eigen)
target_compile_definitions(pivot_yaml PRIVATE PIVOT_DEFAULT_CONFIG_DIR="${PIVOT_DEPLOY_DIR}/config")
# The loaders of the robot, plant, controller and initial-state configuration files.
add_library(pivot_config src/load.cpp src/plant_service_config.cpp src/mpc_service_config.cpp)
target_include_directories(pivot_config PUBLIC include)
target_link_libraries(pivot_config PUBLIC pivot_yaml pivot_model pivot_ode_plant pivot_initial_state pivot_controller)
