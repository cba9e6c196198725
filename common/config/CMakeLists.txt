# Strict YAML reading (YamlReader, ConfigError, resolve_config) and the `service:` section
# every service's file has: yaml-cpp only. Each component's loader lives beside it.
add_library(pivot_yaml src/yaml_reader.cpp src/service_section.cpp)
target_include_directories(pivot_yaml PUBLIC include)
target_link_libraries(pivot_yaml PUBLIC yaml-cpp Eigen3::Eigen)
target_compile_definitions(pivot_yaml PRIVATE PIVOT_DEFAULT_CONFIG_DIR="${PIVOT_DEPLOY_DIR}/config")
