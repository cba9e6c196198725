# The robot as Foxglove scene data (no DDS): for pivot bridge's scene channel.
add_library(pivot_viz src/scene_update.cpp src/terrain_scene.cpp src/view_update.cpp src/estimate_pose.cpp src/service_table.cpp)
target_include_directories(pivot_viz PUBLIC include)
target_link_libraries(pivot_viz PUBLIC pivot_ode_plant pivot_model pivot_terrain PRIVATE nlohmann_json::nlohmann_json)
