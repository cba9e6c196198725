find_package(GTest REQUIRED)
include(GoogleTest)

# gtest_add_tests (a scan of the TEST() macros at configure time) rather than
# gtest_discover_tests: the latter flattens a list of LABELS into separate properties.
function(pivot_gtest target labels timeout)
  gtest_add_tests(TARGET ${target} TEST_LIST tests)
  set_tests_properties(${tests} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
endfunction()

add_library(pivot_test_support INTERFACE)
target_include_directories(pivot_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pivot_test_support INTERFACE pivot_robot_config pivot_plant_config pivot_controller_config pivot_initial_state_config GTest::gtest GTest::gtest_main)

# Unit tests of the math (no DDS).
add_executable(model_test model/model_test.cpp)
target_link_libraries(model_test PRIVATE pivot_test_support)
pivot_gtest(model_test "unit" 300)

# Physics cross-checks: the analytic model against the ODE plant.
add_executable(ode_physics_test plant/ode_physics_test.cpp)
target_link_libraries(ode_physics_test PRIVATE pivot_test_support pivot_ode_plant)
pivot_gtest(ode_physics_test "physics" 300)
add_executable(frictional_contact_test plant/frictional_contact_test.cpp)
target_link_libraries(frictional_contact_test PRIVATE pivot_test_support pivot_walking_sim pivot_controller_config pivot_initial_state_config)
pivot_gtest(frictional_contact_test "physics;walking" 300)

# The plant service over DDS (separate process; each test on its own domain id).
add_executable(plant_service_test plant/plant_service_test.cpp)
target_link_libraries(plant_service_test PRIVATE pivot_test_support pivot_dds)
target_compile_definitions(plant_service_test PRIVATE PIVOT_PLANT_BIN="$<TARGET_FILE:pivot_plant>"
                                                      PIVOT_MUJOCO_PLANT_BIN="$<TARGET_FILE:pivot_mujoco_plant>"
                                                      PIVOT_MJCF="${CMAKE_BINARY_DIR}/share/pivot_biped.xml")
add_dependencies(plant_service_test pivot_plant pivot_mujoco_plant pivot_mjcf_model)
pivot_gtest(plant_service_test "integration;dds" 120)

# The controller's pieces (LIP, momentum transfer, planner, Lie derivatives, FL, MPC).
add_executable(controller_test controller/controller_test.cpp)
target_link_libraries(controller_test PRIVATE pivot_test_support pivot_walking_sim)
pivot_gtest(controller_test "unit;controller" 300)

add_executable(step_adaptation_test controller/step_adaptation_test.cpp)
target_link_libraries(step_adaptation_test PRIVATE pivot_test_support pivot_controller_config)
pivot_gtest(step_adaptation_test "unit;controller" 60)
add_executable(swing_trajectory_test controller/swing_trajectory_test.cpp)
target_link_libraries(swing_trajectory_test PRIVATE pivot_test_support pivot_controller_config)
pivot_gtest(swing_trajectory_test "unit;controller" 60)
add_executable(alip_footstep_test controller/alip_footstep_test.cpp)
target_link_libraries(alip_footstep_test PRIVATE pivot_test_support pivot_controller_config)
pivot_gtest(alip_footstep_test "unit;controller" 60)
add_executable(impact_anticipation_test controller/impact_anticipation_test.cpp)
target_link_libraries(impact_anticipation_test PRIVATE pivot_test_support pivot_walking_sim pivot_controller_config pivot_initial_state_config)
pivot_gtest(impact_anticipation_test "unit;controller;physics" 300)

# Walking on the ODE plant (run alone with: ctest -L walking).
add_executable(walking_test sim/walking_test.cpp)
target_link_libraries(walking_test PRIVATE pivot_test_support pivot_walking_sim)
pivot_gtest(walking_test "walking" 600)

# The state estimator (sensors only).
add_executable(estimator_test estimator/estimator_test.cpp)
target_link_libraries(estimator_test PRIVATE pivot_test_support pivot_walking_sim)
pivot_gtest(estimator_test "unit;estimator" 300)

# The distributed stack over DDS (separate processes).
add_executable(stack_test stack/stack_test.cpp)
target_link_libraries(stack_test PRIVATE pivot_test_support pivot_walking_sim pivot_dds)
target_compile_definitions(stack_test PRIVATE PIVOT_BIN_DIR="${CMAKE_BINARY_DIR}/bin" PIVOT_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config" PIVOT_DEPLOY_DIR="${PIVOT_DEPLOY_DIR}"
                                              PIVOT_MJCF="${CMAKE_BINARY_DIR}/share/pivot_biped.xml")
add_dependencies(stack_test pivot_plant pivot_estimator pivot_planner pivot_mpc pivot_mujoco_plant pivot_mjcf_model)
pivot_gtest(stack_test "integration;dds;walking;realtime" 600)

# The supervisor (pivot up): bad launch files, restarts, clean stop.
add_test(NAME Supervisor.LaunchRestartStop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/supervisor_test.sh)
set_tests_properties(Supervisor.LaunchRestartStop PROPERTIES LABELS "integration;supervisor" TIMEOUT 180)

# pivot tap: unit tests of the DDS-free half (CDR, IDL text, MCAP) ...
add_executable(tap_unit_test tap/tap_unit_test.cpp)
target_link_libraries(tap_unit_test PRIVATE pivot_test_support pivot_tap_core)
pivot_gtest(tap_unit_test "unit;tap" 300)
add_executable(recording_player_test tap/recording_player_test.cpp)
target_link_libraries(recording_player_test PRIVATE pivot_test_support pivot_tap_core)
pivot_gtest(recording_player_test "unit;tap" 60)
# ... and the tool against a type it was not compiled with (tests/tap/Telemetry.idl), with an
# independent MCAP reader under Node.js (tests/tap/node).
idlc_generate(TARGET foreign_msgs FILES tap/Telemetry.idl WARNINGS no-implicit-extensibility)
add_executable(tap_probe tap/tap_probe.cpp)
target_link_libraries(tap_probe PRIVATE foreign_msgs pivot_dds)
add_test(NAME Tap.EchoRecordReplayExport COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tap/tap_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Tap.EchoRecordReplayExport PROPERTIES LABELS "integration;dds;tap" TIMEOUT 180)

# The estimator on recorded sensor data (sensor-replay plant = pivot tap replay).
add_test(NAME Estimator.ReplayOfRecordedSensors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/estimator/estimator_replay_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Estimator.ReplayOfRecordedSensors PROPERTIES LABELS "integration;dds;estimator;realtime" TIMEOUT 120)

# Faults and bad input (bad values in every consumed message type, a second command writer).
add_executable(fault_test stack/fault_test.cpp)
target_link_libraries(fault_test PRIVATE pivot_test_support pivot_dds pivot_stream)
target_compile_definitions(fault_test PRIVATE PIVOT_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(fault_test pivot_plant pivot_estimator pivot_planner pivot_mpc pivot_monitor)
pivot_gtest(fault_test "integration;dds;faults" 120)
# The flood test measures the plant's tick rate: real time (left out of the sanitized runs).
set_tests_properties(Faults.FloodOfCommandsLeavesTheTickRateAndIsCounted PROPERTIES LABELS "integration;dds;faults;realtime")
# It walks a stack for 6 s and expects steps: too slow unoptimised.
set_tests_properties(Faults.AStandbyDeclaringStrength1000IsNeverObeyedWhileThePrimaryIsLive PROPERTIES LABELS "integration;dds;faults;walking")
# Faults in a walking stack: hot standby takeover, killed MPC / estimator, lost packets.
add_test(NAME Faults.KillStandbyAndPacketLoss COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stack/fault_kill_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Faults.KillStandbyAndPacketLoss PROPERTIES LABELS "integration;dds;faults;walking;realtime" TIMEOUT 300)
# No single stage can drop the robot: faults of every stage of both lanes in a real-time walk (pivot up --standby).
add_test(NAME Faults.StandbyLaneSurvivesEveryStageFault COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stack/standby_fault_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Faults.StandbyLaneSurvivesEveryStageFault PROPERTIES LABELS "integration;dds;faults;walking;realtime" TIMEOUT 480)
# Core 0 taken away 20 times for 50 ms (a SCHED_FIFO 99 spinner): lane b and the plant's backup tick answer.
add_test(NAME Faults.CoreZeroStallsAreAnsweredFromCoreOne COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stack/core_stall_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Faults.CoreZeroStallsAreAnsweredFromCoreOne PROPERTIES LABELS "integration;dds;faults;walking;realtime" TIMEOUT 180 SKIP_RETURN_CODE 77)
# A lane's host cut off the network and joined again (pivot up --standby-host: three namespaces; needs root).
add_test(NAME MultiHost.PartitionOfALaneHostIsSurvived COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stack/partition_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(MultiHost.PartitionOfALaneHostIsSurvived PROPERTIES LABELS "integration;dds;multihost;faults;walking;realtime" TIMEOUT 240 SKIP_RETURN_CODE 77)
# Two hosts in two network namespaces joined by a veth pair (needs root: skipped otherwise).
add_test(NAME MultiHost.PlantAndControllersInTwoNamespaces COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stack/multihost_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(MultiHost.PlantAndControllersInTwoNamespaces PROPERTIES LABELS "integration;dds;multihost;walking;realtime" TIMEOUT 120 SKIP_RETURN_CODE 77)
add_test(NAME MultiHost.SecuredPlantAndControllersInTwoNamespaces COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stack/multihost_test.sh ${CMAKE_BINARY_DIR}/bin --secure)
set_tests_properties(MultiHost.SecuredPlantAndControllersInTwoNamespaces PROPERTIES LABELS "integration;dds;multihost;walking;realtime;security" TIMEOUT 120 SKIP_RETURN_CODE 77)

# Fuzzing of everything pivot tap parses from outside (CDR, IDL text, MCAP): the targets are
# built with clang and libFuzzer (tests/fuzz), each run for a bounded time on its seed corpus.
add_executable(make_seeds fuzz/make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE pivot_tap_core)
# pivot compare on a Dask scheduler and two workers (127.0.0.1) gives the serial run's JSON (issue 24).
add_test(NAME Compare.ScaleOutEqualsTheSerialRun COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/compare_scaleout_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Compare.ScaleOutEqualsTheSerialRun PROPERTIES LABELS "integration;walking;compare" TIMEOUT 600)
# 10 s per target (ten of them, one per core at a time: 50 s on 2 cores) in the suite; deploy/pivot fuzz runs them longer.
add_test(NAME Fuzz.ParsersBoundedRun COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${CMAKE_BINARY_DIR} 10)
set_tests_properties(Fuzz.ParsersBoundedRun PROPERTIES LABELS "fuzz" TIMEOUT 420)

# Decisions of the services as pure classes (no DDS, injected time).
add_executable(state_reference_join_test controller/state_reference_join_test.cpp)
target_link_libraries(state_reference_join_test PRIVATE pivot_test_support pivot_controller)
pivot_gtest(state_reference_join_test "unit" 60)
add_executable(command_arbiter_test plant/command_arbiter_test.cpp)
target_link_libraries(command_arbiter_test PRIVATE pivot_test_support pivot_ode_plant)
pivot_gtest(command_arbiter_test "unit" 60)
add_executable(source_arbitration_test plant/source_arbitration_test.cpp)
target_link_libraries(source_arbitration_test PRIVATE pivot_test_support pivot_ode_plant)
pivot_gtest(source_arbitration_test "unit" 60)
add_executable(command_ring_test plant/command_ring_test.cpp)
target_link_libraries(command_ring_test PRIVATE pivot_test_support pivot_plant_stage)
pivot_gtest(command_ring_test "unit" 60)
add_executable(relay_keeper_test plant/relay_keeper_test.cpp)
target_link_libraries(relay_keeper_test PRIVATE pivot_test_support pivot_plant_stage)
pivot_gtest(relay_keeper_test "unit" 30)
add_executable(sample_handoff_test realtime/sample_handoff_test.cpp)
target_link_libraries(sample_handoff_test PRIVATE pivot_test_support pivot_realtime)
pivot_gtest(sample_handoff_test "unit" 30)
add_executable(authority_test dds/authority_test.cpp)
target_link_libraries(authority_test PRIVATE pivot_test_support pivot_dds)
pivot_gtest(authority_test "unit" 60)
add_executable(fault_switch_test dds/fault_switch_test.cpp)
target_link_libraries(fault_switch_test PRIVATE pivot_test_support pivot_dds)
pivot_gtest(fault_switch_test "unit" 60)
add_executable(convert_test dds/convert_test.cpp)
target_link_libraries(convert_test PRIVATE pivot_test_support pivot_dds_convert)
pivot_gtest(convert_test "unit" 60)
# The supervisor's decisions (deploy/tools/supervision.py): ready, hung, restart, budget.
add_test(NAME Supervision.Decisions COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/supervision_test.py)
set_tests_properties(Supervision.Decisions PROPERTIES LABELS "unit;supervisor" TIMEOUT 60)
add_executable(quantiles_test latency/quantiles_test.cpp)
target_link_libraries(quantiles_test PRIVATE pivot_test_support pivot_latency)
pivot_gtest(quantiles_test "unit" 60)
# One tag form for the paper's equations in code and docs ([PA eq. N]).
add_test(NAME Docs.OneEquationTagForm COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_equation_tags.py)
set_tests_properties(Docs.OneEquationTagForm PROPERTIES LABELS "unit" TIMEOUT 60)
# deploy/launch/topics.yaml (the permissions' source) and docs/architecture.md say the same.
add_test(NAME Docs.ReadmeLayoutNamesEveryFolder COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_readme_layout.py)
set_tests_properties(Docs.ReadmeLayoutNamesEveryFolder PROPERTIES LABELS "unit" TIMEOUT 60)
add_test(NAME Format.TheTreeIsClangFormatted COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_format.sh)
set_tests_properties(Format.TheTreeIsClangFormatted PROPERTIES LABELS "unit" TIMEOUT 120 SKIP_RETURN_CODE 77)
# Every figure in the docs names the plant and contact that produced it.
add_test(NAME Docs.EveryFigureNamesItsPlantAndContact COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_figure_labels.py)
set_tests_properties(Docs.EveryFigureNamesItsPlantAndContact PROPERTIES LABELS "unit" TIMEOUT 60)
add_test(NAME Docs.TopicGraphMatchesArchitecture COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_topic_graph.py)
set_tests_properties(Docs.TopicGraphMatchesArchitecture PROPERTIES LABELS "unit" TIMEOUT 60)
# pivot tap record / hz on a walking stack in real time: no sample lost, memory flat.
add_test(NAME Tap.RecordAWalkWithoutLoss COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tap/record_walk_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Tap.RecordAWalkWithoutLoss PROPERTIES LABELS "integration;dds;tap;realtime" TIMEOUT 240)
add_executable(plant_stage_test plant/plant_stage_test.cpp)
target_link_libraries(plant_stage_test PRIVATE pivot_test_support pivot_plant_stage)
pivot_gtest(plant_stage_test "unit" 120)
add_executable(answer_cache_test stream/answer_cache_test.cpp)
target_link_libraries(answer_cache_test PRIVATE pivot_test_support pivot_stream)
pivot_gtest(answer_cache_test "unit" 60)
add_executable(sequence_gaps_test stream/sequence_gaps_test.cpp)
target_link_libraries(sequence_gaps_test PRIVATE pivot_test_support pivot_stream)
pivot_gtest(sequence_gaps_test "unit" 60)
# DDS Security: outsiders, read-only identities, refused credentials, the wire (domains 193-196).
add_executable(security_test stack/security_test.cpp)
target_link_libraries(security_test PRIVATE pivot_test_support pivot_dds)
target_compile_definitions(security_test PRIVATE PIVOT_BIN_DIR="${CMAKE_BINARY_DIR}/bin" PIVOT_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config" PIVOT_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                 PIVOT_DEPLOY_DIR="${PIVOT_DEPLOY_DIR}")
add_dependencies(security_test pivot_plant pivot_estimator pivot_planner pivot_mpc pivot_chain pivot_status_watch)
pivot_gtest(security_test "integration;dds;security" 180)
# These walk a stack and count its samples: too slow unoptimised (left out of the sanitized runs).
set_tests_properties(Security.AnUnsecuredParticipantSeesNothingAndCannotCommand Security.AStandbyIdentityDeclaringStrength100IsNeverObeyedWhileThePrimaryIsLive
                     Security.TheWireCarriesNoPlaintext Security.TheComposedChainWalksAsOneIdentity PROPERTIES LABELS "integration;dds;security;walking")
add_executable(bridge_test bridge/bridge_test.cpp)
target_link_libraries(bridge_test PRIVATE pivot_test_support pivot_bridge_core pivot_viz)
pivot_gtest(bridge_test "unit" 60)
# A DDS program that is not Pivot's (C, Cyclone and idl/ only) reads the secured stack.
add_executable(sensor_reader external/sensor_reader.c)
target_link_libraries(sensor_reader PRIVATE pivot_msgs CycloneDDS::ddsc)
set_target_properties(sensor_reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_test(NAME Security.APlainCycloneProgramReadsTheSecuredStack COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/external/external_reader_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Security.APlainCycloneProgramReadsTheSecuredStack PROPERTIES LABELS "integration;dds;security" TIMEOUT 60)
add_executable(access_gate_test bridge/access_gate_test.cpp)
target_link_libraries(access_gate_test PRIVATE pivot_test_support pivot_bridge_core)
pivot_gtest(access_gate_test "unit;security" 60)
add_executable(terrain_scene_test viz/terrain_scene_test.cpp)
target_link_libraries(terrain_scene_test PRIVATE pivot_test_support pivot_viz nlohmann_json::nlohmann_json)
pivot_gtest(terrain_scene_test "unit" 60)
add_executable(service_table_test viz/service_table_test.cpp)
target_link_libraries(service_table_test PRIVATE pivot_test_support pivot_viz)
pivot_gtest(service_table_test "unit" 60)
# pivot bridge on a walking stack: the Foxglove reference client, a client that never reads.
add_test(NAME Bridge.FoxgloveClientAndASlowClient COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bridge/bridge_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Bridge.FoxgloveClientAndASlowClient PROPERTIES LABELS "integration;dds;bridge;realtime" TIMEOUT 180 SKIP_RETURN_CODE 77)
# --allow-publish on a secured domain needs an identity granted the topic (issue 22).
add_test(NAME Bridge.AllowPublishNeedsAnIdentityGrantedTheTopic COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bridge/publish_identity_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Bridge.AllowPublishNeedsAnIdentityGrantedTheTopic PROPERTIES LABELS "integration;dds;bridge;security" TIMEOUT 60)
add_test(NAME Bridge.LiveViewInHeadlessChromium COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bridge/view_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Bridge.LiveViewInHeadlessChromium PROPERTIES LABELS "integration;dds;bridge;walking" TIMEOUT 180 SKIP_RETURN_CODE 77)
# The same on rough ground (issue 24): the bridge draws the terrain around the robot on /pivot/terrain.
add_test(NAME Bridge.LiveViewDrawsTheTerrain COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bridge/view_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Bridge.LiveViewDrawsTheTerrain PROPERTIES LABELS "integration;dds;bridge;walking" TIMEOUT 180 SKIP_RETURN_CODE 77
                     ENVIRONMENT "PIVOT_VIEW_TERRAIN=terrain/rough_2cm.yaml;PIVOT_VIEW_DOMAIN=137")
add_test(NAME Bridge.ViewPlaysARecordingInHeadlessChromium COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bridge/playback_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Bridge.ViewPlaysARecordingInHeadlessChromium PROPERTIES LABELS "integration;dds;bridge;walking" TIMEOUT 240 SKIP_RETURN_CODE 77)
add_test(NAME Bridge.FiftyClientsOnEveryTopicLeaveTheTickRate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bridge/crowd_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Bridge.FiftyClientsOnEveryTopicLeaveTheTickRate PROPERTIES LABELS "integration;dds;bridge;realtime" TIMEOUT 150 SKIP_RETURN_CODE 77)
add_test(NAME Urdf.MatchesRobotYaml COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_urdf.py)
set_tests_properties(Urdf.MatchesRobotYaml PROPERTIES LABELS "unit" TIMEOUT 60)

# JointCommand's liveliness lease: asserted by each command, lost when they stop (domain 212).
add_executable(command_liveliness_test dds/command_liveliness_test.cpp)
target_link_libraries(command_liveliness_test PRIVATE pivot_test_support pivot_dds)
pivot_gtest(command_liveliness_test "unit;dds" 60)

# Issue 11's decisions: delivery and placement keys, placement's skip-and-say, the per-hop
# table, the input pump in both deliveries (domains 147, 148).
add_executable(latency_plumbing_test dds/latency_plumbing_test.cpp)
target_link_libraries(latency_plumbing_test PRIVATE pivot_test_support pivot_dds pivot_realtime pivot_walking_sim pivot_stream pivot_latency)
pivot_gtest(latency_plumbing_test "unit;dds" 60)

# Model error factors and a plant that differs from the controller's model.
add_executable(robot_scaling_test model/robot_scaling_test.cpp)
target_link_libraries(robot_scaling_test PRIVATE pivot_test_support pivot_walking_sim)
pivot_gtest(robot_scaling_test "unit" 120)

# Push and model-error trials, and the bisection of pivot robustness.
add_executable(robustness_test sim/robustness_test.cpp)
target_link_libraries(robustness_test PRIVATE pivot_test_support pivot_walking_sim)
pivot_gtest(robustness_test "walking" 300)
add_executable(scheduled_push_test sim/scheduled_push_test.cpp)
target_link_libraries(scheduled_push_test PRIVATE pivot_test_support pivot_walking_sim)
pivot_gtest(scheduled_push_test "walking" 120)

# Walking speed as a gait parameter and what a `pivot gait` line means.
add_executable(gait_command_test controller/gait_command_test.cpp)
target_link_libraries(gait_command_test PRIVATE pivot_test_support pivot_controller)
pivot_gtest(gait_command_test "unit" 60)

# What a SimControl command line means (pivot push / pause / resume / reset / clock).
add_executable(sim_command_line_test plant/sim_command_line_test.cpp)
target_link_libraries(sim_command_line_test PRIVATE pivot_test_support pivot_sim_command)
pivot_gtest(sim_command_line_test "unit" 60)

# pivot push / pause / resume on a lockstep walk through pivot_simctl (domain 156).
add_test(NAME Live.PushPauseResumeOnALockstepWalk COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/stack/live_commands_test.py ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Live.PushPauseResumeOnALockstepWalk PROPERTIES LABELS "integration;dds;walking" TIMEOUT 240)

# pivot gait --speed on a lockstep walk through pivot_gaitctl: on the new orbit within 15 steps (domain 157).
add_test(NAME Live.SpeedChangeConvergesOntoTheNewOrbit COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/stack/speed_change_test.py ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Live.SpeedChangeConvergesOntoTheNewOrbit PROPERTIES LABELS "integration;dds;walking" TIMEOUT 240)

# The plant's backup tick (plant.yaml: backup_tick, off by default) against its core taken away for 4 ms 50 times (domain 189; SCHED_FIFO: skipped where not permitted).
add_test(NAME Plant.BackupTickServesTheTicksOfAStalledCore COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plant/backup_tick_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Plant.BackupTickServesTheTicksOfAStalledCore PROPERTIES LABELS "integration;dds;realtime" TIMEOUT 60 SKIP_RETURN_CODE 77)

# The attacker suite (docs/security.md, "Attacks"): each a real program doing what an attacker
# would, failing if the attack works. deploy/pivot test -L attack runs them alone.
foreach(_t IN ITEMS Security.AnUnsecuredParticipantSeesNothingAndCannotCommand
                    Security.AStandbyIdentityDeclaringStrength100IsNeverObeyedWhileThePrimaryIsLive
                    Faults.AStandbyDeclaringStrength1000IsNeverObeyedWhileThePrimaryIsLive
                    Security.AStageFakingAnotherStagesHeartbeatIsRefused Security.ARevokedIdentityIsRefusedEvenFromAKeptCopy
                    Security.ForgedExpiredAndAlteredCredentialsAreRefused Security.TheWireCarriesNoPlaintext
                    Security.AProcessWithoutAnIdentityRefusesTheDomain Bridge.FoxgloveClientAndASlowClient
                    Bridge.FiftyClientsOnEveryTopicLeaveTheTickRate Live.PushPauseResumeOnALockstepWalk
                    Live.SpeedChangeConvergesOntoTheNewOrbit)
  set_property(TEST "${_t}" APPEND PROPERTY LABELS attack)
endforeach()

# (Keep this last.) Tests check behaviour, not speed: no test pins cores or runs at SCHED_FIFO (a lockstep stack
# at SCHED_FIFO would starve a test running beside it), except the real-time stack test, which
# runs the shipped placement, and PlantService.LaneBsSensorStreamCarriesEverySampleOfLaneAs,
# whose real-time plant (1 kHz, a quarter of a core) runs it for a second: lane b's sensor
# thread exists only with the backup tick, a placement. Placement's own decisions: latency_plumbing_test.
# Every process is secure by default and refuses a domain without an identity; the tests of
# behaviour other than security run their processes --insecure (PIVOT_INSECURE=1), the security
# tests give each process its identity (security_test, Stack.SecureLockstepWalksLikeTheOneProcessWiring,
# MultiHost.Secured...) and check the refusal itself (Security.AProcessWithoutAnIdentityRefusesTheDomain).
get_property(_pivot_tests DIRECTORY PROPERTY TESTS)
foreach(_t IN LISTS _pivot_tests)
  set_property(TEST "${_t}" APPEND PROPERTY ENVIRONMENT "PIVOT_PLACEMENT=off" "PIVOT_INSECURE=1")
endforeach()
set_property(TEST "Stack.RealtimeWalksTwentySeconds" "Bridge.FiftyClientsOnEveryTopicLeaveTheTickRate" APPEND PROPERTY ENVIRONMENT "PIVOT_PLACEMENT=on")

# The MuJoCo plant's driver rules and its model against Pivot's kinematics (services/mujoco_plant).
add_executable(mujoco_plant_test mujoco_plant/mujoco_plant_test.cpp)
target_link_libraries(mujoco_plant_test PRIVATE pivot_test_support pivot_mujoco_driver pivot_ode_plant)
target_compile_definitions(mujoco_plant_test PRIVATE PIVOT_MJCF="${CMAKE_BINARY_DIR}/share/pivot_biped.xml" PIVOT_MJCF_BIN="$<TARGET_FILE:pivot_mjcf>")
add_dependencies(mujoco_plant_test pivot_mjcf_model pivot_mjcf)
pivot_gtest(mujoco_plant_test "unit;physics;mujoco" 120)
# The command line of every program: CLI11 with one exit-code rule (common/cli), and each
# program's bad value refused with exit 2 (tests/tools/check_command_lines.py).
add_executable(command_line_test cli/command_line_test.cpp)
target_link_libraries(command_line_test PRIVATE pivot_cli pivot_dds GTest::gtest GTest::gtest_main)
pivot_gtest(command_line_test "unit" 60)
add_test(NAME CommandLine.EveryProgramRefusesABadValueWithExitTwo
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_command_lines.py ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(CommandLine.EveryProgramRefusesABadValueWithExitTwo PROPERTIES LABELS "unit" TIMEOUT 120)
# The run folder (summary.json, steps.csv) pivot sim and the monitor write.
add_executable(run_folder_test sim/run_folder_test.cpp)
target_link_libraries(run_folder_test PRIVATE pivot_test_support pivot_walking_sim)
pivot_gtest(run_folder_test "unit" 60)
# deploy/pivot skips setup and build when nothing changed (stamps), and redoes each after a change.
add_test(NAME Deploy.PivotSkipsSetupAndBuildWhenNothingChanged COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/stamps_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(Deploy.PivotSkipsSetupAndBuildWhenNothingChanged PROPERTIES LABELS "unit" TIMEOUT 300)
# The fault tests' judge of a damping entry (deploy/tools/damping_events.py), case by case.
add_test(NAME Deploy.DampingEntriesAreJudgedCoveredOrUncovered COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/damping_events_test.py)
set_tests_properties(Deploy.DampingEntriesAreJudgedCoveredOrUncovered PROPERTIES LABELS "unit;faults" TIMEOUT 30)
# How pivot bench --faults reads the plant's switch lines (deploy/tools/fault_bench.py).
add_test(NAME Deploy.FaultBenchReadsEverySwitchLine COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/fault_bench_test.py)
set_tests_properties(Deploy.FaultBenchReadsEverySwitchLine PROPERTIES LABELS "unit;faults" TIMEOUT 30)
# Its latency figure: alternating pairs of walks without and with the standby lane, medians.
add_test(NAME Deploy.FaultBenchLatencyIsTheMedianOfAlternatingRounds COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/fault_bench_latency_test.py)
set_tests_properties(Deploy.FaultBenchLatencyIsTheMedianOfAlternatingRounds PROPERTIES LABELS "unit;faults" TIMEOUT 30)
# How deploy/tools/wake_latency.py reads a scheduler trace (what held a core while a stage waited).
add_test(NAME Deploy.WakeLatencyReadsASchedulerTrace COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/wake_latency_test.py)
set_tests_properties(Deploy.WakeLatencyReadsASchedulerTrace PROPERTIES LABELS "unit" TIMEOUT 30)
# What the MPC answers each paired sample with (the MPC service's decisions).
add_executable(mpc_responder_test controller/mpc_responder_test.cpp)
target_link_libraries(mpc_responder_test PRIVATE pivot_test_support)
pivot_gtest(mpc_responder_test "unit;controller" 120)
# The plant's clock and threads on a fake transport.
add_executable(plant_tick_server_test plant/plant_tick_server_test.cpp)
target_link_libraries(plant_tick_server_test PRIVATE pivot_test_support pivot_plant_stage)
pivot_gtest(plant_tick_server_test "unit" 60)

# The terrain (terrain.yaml): heights, friction, the grid, the loader; the ODE plant's ground.
add_executable(terrain_test terrain/terrain_test.cpp)
target_link_libraries(terrain_test PRIVATE pivot_terrain GTest::gtest GTest::gtest_main)
pivot_gtest(terrain_test "unit" 60)
add_executable(ode_ground_test plant/ode_ground_test.cpp)
target_include_directories(ode_ground_test PRIVATE ${PROJECT_SOURCE_DIR}/common/plant/src)
target_link_libraries(ode_ground_test PRIVATE pivot_ode_plant PkgConfig::ODE GTest::gtest GTest::gtest_main)
pivot_gtest(ode_ground_test "unit;physics" 60)

# An added sensor->command delay in the one-process wiring (pivot::CommandDelay): the plant's
# arbiter on late answers; the default walks 100 steps at 5 ms.
add_executable(command_delay_test sim/command_delay_test.cpp)
target_link_libraries(command_delay_test PRIVATE pivot_test_support pivot_walking_sim pivot_plant_config pivot_controller_config)
pivot_gtest(command_delay_test "physics;walking" 300)
add_executable(alip_walk_test sim/alip_walk_test.cpp)
target_link_libraries(alip_walk_test PRIVATE pivot_test_support pivot_walking_sim pivot_controller_config pivot_initial_state_config)
pivot_gtest(alip_walk_test "physics;walking" 300)

# Sensor noise (deploy/config/noise/consumer.yaml) through the estimator, one-process wiring.
add_executable(sensor_noise_test sim/sensor_noise_test.cpp)
target_link_libraries(sensor_noise_test PRIVATE pivot_test_support pivot_walking_sim pivot_plant_config pivot_controller_config pivot_estimator_config)
pivot_gtest(sensor_noise_test "physics;walking" 300)

# Blind walking over deploy/config/terrain/ (the ODE plant; the controller never reads the terrain).
add_executable(terrain_walk_test sim/terrain_walk_test.cpp)
target_link_libraries(terrain_walk_test PRIVATE pivot_test_support pivot_walking_sim)
pivot_gtest(terrain_walk_test "physics;walking" 300)
