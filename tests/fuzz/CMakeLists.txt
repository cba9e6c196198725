# libFuzzer targets for everything `pivot tap` parses from outside: CDR samples against a
# type, OMG IDL text (MCAP schemas), MCAP files, samples typed in for tap pub (JSON/YAML); and
# the bridge's: its clients' frames, the timeline commands of a played recording. A project of its own, built with clang
# (-fsanitize=fuzzer,address,undefined) by tests/fuzz/run_fuzz.sh; it compiles the DDS-free
# tap library's sources directly, so nothing else of Pivot needs clang.
cmake_minimum_required(VERSION 3.25)
project(pivot_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): CXX=clang++")
endif()
set(TAP ${CMAKE_CURRENT_SOURCE_DIR}/../../common/tap)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
set(SAN -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
add_library(tap_core_fuzz STATIC ${TAP}/src/type_model.cpp ${TAP}/src/cdr_decode.cpp ${TAP}/src/cdr_encode.cpp
                                 ${TAP}/src/value_text.cpp ${TAP}/src/idl_text.cpp ${TAP}/src/mcap.cpp ${TAP}/src/value.cpp)
target_include_directories(tap_core_fuzz PUBLIC ${TAP}/include)
target_compile_options(tap_core_fuzz PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
find_package(yaml-cpp REQUIRED)
target_link_libraries(tap_core_fuzz PRIVATE PkgConfig::ZSTD yaml-cpp)
foreach(t fuzz_cdr_decode fuzz_idl_text fuzz_mcap_reader fuzz_value_text)
  add_executable(${t} ${t}.cpp)
  target_compile_options(${t} PRIVATE ${SAN})
  target_link_options(${t} PRIVATE ${SAN})
  target_link_libraries(${t} PRIVATE tap_core_fuzz PkgConfig::ZSTD yaml-cpp)
endforeach()

# The timeline's commands of a played recording (POST /playback, the bridge's --play).
add_executable(fuzz_playback_control fuzz_playback_control.cpp ${TAP}/src/recording_player.cpp)
target_include_directories(fuzz_playback_control PRIVATE ${TAP}/include)
target_compile_options(fuzz_playback_control PRIVATE ${SAN})
target_link_options(fuzz_playback_control PRIVATE ${SAN})

# The bridge's client input (Foxglove protocol JSON, nlohmann-json).
find_package(nlohmann_json REQUIRED)
set(BRIDGE ${CMAKE_CURRENT_SOURCE_DIR}/../../common/bridge)
add_executable(fuzz_bridge_client fuzz_bridge_client.cpp ${BRIDGE}/src/foxglove_protocol.cpp)
target_include_directories(fuzz_bridge_client PRIVATE ${BRIDGE}/include)
target_compile_options(fuzz_bridge_client PRIVATE ${SAN})
target_link_options(fuzz_bridge_client PRIVATE ${SAN})
target_link_libraries(fuzz_bridge_client PRIVATE nlohmann_json::nlohmann_json)

# terrain.yaml (both plants' ground): the loader and the strict YAML reader it uses.
find_package(Eigen3 REQUIRED)
set(CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/../../common/config)
set(TERRAIN ${CMAKE_CURRENT_SOURCE_DIR}/../../common/terrain)
add_executable(fuzz_terrain fuzz_terrain.cpp ${TERRAIN}/src/terrain.cpp ${TERRAIN}/src/terrain_loader.cpp ${CONFIG}/src/yaml_reader.cpp)
target_include_directories(fuzz_terrain PRIVATE ${TERRAIN}/include ${CONFIG}/include)
target_compile_definitions(fuzz_terrain PRIVATE PIVOT_DEFAULT_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../deploy/config")
target_compile_options(fuzz_terrain PRIVATE ${SAN})
target_link_options(fuzz_terrain PRIVATE ${SAN})
target_link_libraries(fuzz_terrain PRIVATE yaml-cpp Eigen3::Eigen)

# plant.yaml's physics section and noise files: the plant config loader, its validation, the
# terrain loader it names and the strict YAML reader.
set(PLANT ${CMAKE_CURRENT_SOURCE_DIR}/../../common/plant)
add_executable(fuzz_plant_physics fuzz_plant_physics.cpp ${PLANT}/src/plant_config.cpp ${PLANT}/src/plant_config_loader.cpp
                                  ${TERRAIN}/src/terrain.cpp ${TERRAIN}/src/terrain_loader.cpp ${CONFIG}/src/yaml_reader.cpp)
target_include_directories(fuzz_plant_physics PRIVATE ${PLANT}/include ${TERRAIN}/include ${CONFIG}/include)
target_compile_definitions(fuzz_plant_physics PRIVATE PIVOT_DEFAULT_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../deploy/config")
target_compile_options(fuzz_plant_physics PRIVATE ${SAN})
target_link_options(fuzz_plant_physics PRIVATE ${SAN})
target_link_libraries(fuzz_plant_physics PRIVATE yaml-cpp Eigen3::Eigen)

# controller.yaml's gait section: the gait loader, GaitParameters::validate, the step planners
# (header-only, plan_step) and the strict YAML reader.
set(CONTROLLER ${CMAKE_CURRENT_SOURCE_DIR}/../../common/controller)
add_executable(fuzz_gait_parameters fuzz_gait_parameters.cpp ${CONTROLLER}/src/gait_parameters_loader.cpp
                                    ${CONTROLLER}/src/gait_planner.cpp ${CONFIG}/src/yaml_reader.cpp)
target_include_directories(fuzz_gait_parameters PRIVATE ${CONTROLLER}/include ${CONFIG}/include)
target_compile_definitions(fuzz_gait_parameters PRIVATE PIVOT_DEFAULT_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../deploy/config")
target_compile_options(fuzz_gait_parameters PRIVATE ${SAN})
target_link_options(fuzz_gait_parameters PRIVATE ${SAN})
target_link_libraries(fuzz_gait_parameters PRIVATE yaml-cpp Eigen3::Eigen)

# The plant's second intake: the shared-memory ring a relay process fills (records and counters
# as the other process left them).
add_executable(fuzz_command_ring fuzz_command_ring.cpp ${PLANT}/src/command_ring.cpp)
target_include_directories(fuzz_command_ring PRIVATE ${PLANT}/include ${CMAKE_CURRENT_SOURCE_DIR}/../../common/model/include)
target_compile_options(fuzz_command_ring PRIVATE ${SAN})
target_link_options(fuzz_command_ring PRIVATE ${SAN})
target_link_libraries(fuzz_command_ring PRIVATE Eigen3::Eigen)
