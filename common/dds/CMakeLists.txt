# The small DDS layer: RAII wrappers, QoS profiles, loopback default config.
add_library(pivot_dds src/dds.cpp src/status.cpp src/service.cpp src/writer_count.cpp src/authority.cpp src/security.cpp src/input_pump.cpp src/fault_switch.cpp)
target_include_directories(pivot_dds PUBLIC include)
target_link_libraries(pivot_dds PUBLIC CycloneDDS::ddsc pivot_msgs pivot_yaml pivot_log pivot_realtime pivot_cli)
target_compile_definitions(pivot_dds PRIVATE PIVOT_DEFAULT_DDS_CONFIG="${PIVOT_DEPLOY_DIR}/dds/loopback.xml")
# Cyclone's DDS Security plugins (Debian: a folder beside libddsc, or libddsc's own folder).
get_target_property(_ddsc_location CycloneDDS::ddsc IMPORTED_LOCATION_RELEASE)
if(NOT _ddsc_location)
  get_target_property(_ddsc_location CycloneDDS::ddsc IMPORTED_LOCATION_NONE)
endif()
if(NOT _ddsc_location)
  get_target_property(_ddsc_location CycloneDDS::ddsc LOCATION)
endif()
get_filename_component(_ddsc_dir "${_ddsc_location}" DIRECTORY)
find_path(PIVOT_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so PATHS "${_ddsc_dir}/libddsc0debian" "${_ddsc_dir}" NO_DEFAULT_PATH)
if(NOT PIVOT_DDS_SECURITY_PLUGIN_DIR)
  message(FATAL_ERROR "Cyclone DDS's security plugins (libdds_security_auth.so) not found near ${_ddsc_location}")
endif()
target_compile_definitions(pivot_dds PRIVATE PIVOT_DDS_SECURITY_PLUGIN_DIR="${PIVOT_DDS_SECURITY_PLUGIN_DIR}")

# Message <-> library type translators (one pair per message).
add_library(pivot_dds_convert src/convert.cpp src/command_intake.cpp)
target_include_directories(pivot_dds_convert PUBLIC include)
target_link_libraries(pivot_dds_convert PUBLIC pivot_dds pivot_controller pivot_model pivot_ode_plant)

# A run's tick table from GroundTruth + GaitReference (the monitor live, pivot_table offline).
add_library(pivot_dds_records src/tick_record.cpp)
target_include_directories(pivot_dds_records PUBLIC include)
target_link_libraries(pivot_dds_records PUBLIC pivot_dds_convert pivot_walking_sim)

# The typeless side of DDS (discovery survey, raw-CDR readers and writers of any topic, XTypes
# type objects): pivot_tap and pivot_bridge.
add_library(pivot_dds_tap STATIC src/topic_probe.cpp src/topic_publisher.cpp src/type_objects.cpp src/raw_cdr_type.cpp src/recording_writers.cpp src/recording_playback.cpp)
target_include_directories(pivot_dds_tap PUBLIC include)
target_link_libraries(pivot_dds_tap PUBLIC pivot_tap_core pivot_dds)
