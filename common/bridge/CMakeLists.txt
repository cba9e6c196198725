# The Foxglove WebSocket protocol and the per-client latest-sample queue (no sockets, no DDS).
add_library(pivot_bridge_core src/foxglove_protocol.cpp src/client_session.cpp src/access_gate.cpp)
target_include_directories(pivot_bridge_core PUBLIC include)
target_link_libraries(pivot_bridge_core PUBLIC nlohmann_json::nlohmann_json)
