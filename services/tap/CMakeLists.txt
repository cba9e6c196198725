# The DDS side of pivot_tap (discovery survey, typeless readers, XTypes type objects), also used
# by pivot_bridge.
add_library(pivot_tap_dds STATIC topic_probe.cpp topic_publisher.cpp type_objects.cpp raw_cdr_type.cpp)
target_include_directories(pivot_tap_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pivot_tap_dds PUBLIC pivot_tap_core pivot_dds)
# pivot_tap: the stack's own DDS tool (list, echo, hz, pub, record, replay, export); works on any
# topic of the domain from the XTypes type information its writers publish.
add_executable(pivot_tap pivot_tap.cpp)
target_link_libraries(pivot_tap PRIVATE pivot_tap_dds)
