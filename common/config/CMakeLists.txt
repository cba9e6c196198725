# Strict YAML configuration: robot parameters, plant settings, named initial states.
add_library(pivot_config src/yaml_reader.cpp src/load.cpp)
target_include_directories(pivot_config PUBLIC include)
target_link_libraries(pivot_config PUBLIC yaml-cpp pivot_model pivot_ode_plant pivot_initial_state pivot_controller)
target_compile_definitions(pivot_config PRIVATE PIVOT_DEFAULT_CONFIG_DIR="${PIVOT_DEPLOY_DIR}/config")
