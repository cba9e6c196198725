# pivot_bridge: Foxglove WebSocket server (websocketpp + standalone asio, header-only Debian
# packages) for every typed topic of the domain, a scene channel, and the live view's files.
find_package(Threads REQUIRED)
add_executable(pivot_bridge pivot_bridge.cpp)
target_compile_definitions(pivot_bridge PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(pivot_bridge PRIVATE pivot_dds_tap pivot_bridge_core pivot_viz pivot_plant_config pivot_dds_convert pivot_robot_config pivot_log nlohmann_json::nlohmann_json Threads::Threads)
# websocketpp 0.8.2 (Debian) does not compile as C++20 (template-ids on constructors): this one
# file is C++17.
set_target_properties(pivot_bridge PROPERTIES CXX_STANDARD 17)
