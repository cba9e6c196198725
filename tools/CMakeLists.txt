# Offline and command-line programs: analysis (sim, poincare, robustness, bench, jitter, table,
# ddsping), the MuJoCo model export, the DDS tap, the operator's commands (simctl, gaitctl, estop) and the supervisor's
# status watch. The DDS services are in services/.
add_subdirectory(analysis)
add_subdirectory(command)
add_subdirectory(tap)
add_subdirectory(status_watch)
add_subdirectory(model_export)
