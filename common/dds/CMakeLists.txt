# The small DDS layer: RAII wrappers, QoS profiles, loopback default config.
add_library(pivot_dds src/dds.cpp src/status.cpp src/service.cpp src/ownership.cpp)
target_include_directories(pivot_dds PUBLIC include)
target_link_libraries(pivot_dds PUBLIC CycloneDDS::ddsc pivot_msgs pivot_yaml pivot_log)
target_compile_definitions(pivot_dds PRIVATE PIVOT_DEFAULT_DDS_CONFIG="${PIVOT_DEPLOY_DIR}/dds/loopback.xml")

# Message <-> library type translators (one pair per message).
add_library(pivot_dds_convert src/convert.cpp)
target_include_directories(pivot_dds_convert PUBLIC include)
target_link_libraries(pivot_dds_convert PUBLIC pivot_dds pivot_controller pivot_model pivot_ode_plant)

# A run's tick table from GroundTruth + GaitReference (the monitor live, pivot_table offline).
add_library(pivot_dds_records src/tick_record.cpp)
target_include_directories(pivot_dds_records PUBLIC include)
target_link_libraries(pivot_dds_records PUBLIC pivot_dds_convert pivot_walking_sim)
