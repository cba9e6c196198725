# pivot_mujoco_plant: the biped in MuJoCo (Debian's libmujoco-dev), written against
# docs/hardware.md and the IDL only: it links no Pivot library but the generated messages.
# Debian's mujoco::mujoco target names a missing qhull include folder, so the library is found
# by hand.
find_path(PIVOT_MUJOCO_INCLUDE mujoco/mujoco.h REQUIRED)
find_library(PIVOT_MUJOCO_LIBRARY mujoco REQUIRED)
add_library(pivot_mujoco_driver command_gate.cpp mujoco_biped.cpp)
target_include_directories(pivot_mujoco_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(pivot_mujoco_driver SYSTEM PUBLIC ${PIVOT_MUJOCO_INCLUDE})
target_link_libraries(pivot_mujoco_driver PUBLIC pivot_msgs ${PIVOT_MUJOCO_LIBRARY})
add_executable(pivot_mujoco_plant mujoco_plant.cpp)
target_link_libraries(pivot_mujoco_plant PRIVATE pivot_mujoco_driver CycloneDDS::ddsc CLI11::CLI11)
target_compile_definitions(pivot_mujoco_plant PRIVATE PIVOT_DDS_SECURITY_PLUGIN_DIR="${PIVOT_DDS_SECURITY_PLUGIN_DIR}"
                                                      PIVOT_DEFAULT_DDS_CONFIG="${PIVOT_DEPLOY_DIR}/dds/loopback.xml")
