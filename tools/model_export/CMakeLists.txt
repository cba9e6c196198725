# pivot_mjcf: the MuJoCo model (MJCF) of the robot, generated from the configs; the build writes
# it to build/share/pivot_biped.xml, services/mujoco_plant's input (docs/hardware.md).
add_executable(pivot_mjcf pivot_mjcf.cpp)
target_link_libraries(pivot_mjcf PRIVATE pivot_cli pivot_initial_state_config pivot_plant_config pivot_robot_config pivot_log)
set(PIVOT_MJCF ${CMAKE_BINARY_DIR}/share/pivot_biped.xml)
set(PIVOT_CONFIG ${PROJECT_SOURCE_DIR}/deploy/config)
add_custom_command(
  OUTPUT ${PIVOT_MJCF}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share
  COMMAND pivot_mjcf -o ${PIVOT_MJCF} --robot ${PIVOT_CONFIG}/robot.yaml --plant ${PIVOT_CONFIG}/plant.yaml
          --initial-states ${PIVOT_CONFIG}/initial_states.yaml
  DEPENDS pivot_mjcf ${PIVOT_CONFIG}/robot.yaml ${PIVOT_CONFIG}/plant.yaml ${PIVOT_CONFIG}/initial_states.yaml
  COMMENT "MJCF of the biped: ${PIVOT_MJCF}")
add_custom_target(pivot_mjcf_model ALL DEPENDS ${PIVOT_MJCF})
