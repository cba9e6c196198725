# The small DDS layer: RAII wrappers, QoS profiles, loopback default config.
add_library(pivot_dds src/dds.cpp src/status.cpp src/service.cpp src/ownership.cpp)
target_include_directories(pivot_dds PUBLIC include)
target_link_libraries(pivot_dds PUBLIC CycloneDDS::ddsc pivot_msgs)
target_compile_definitions(pivot_dds PRIVATE PIVOT_DEFAULT_DDS_CONFIG="${PIVOT_DEPLOY_DIR}/dds/loopback.xml")
