# pivot_tap: the stack's own DDS tool (list, echo, hz, record, replay, export); works on any
# topic of the domain from the XTypes type information its writers publish.
add_executable(pivot_tap pivot_tap.cpp topic_probe.cpp type_objects.cpp raw_cdr_type.cpp)
target_link_libraries(pivot_tap PRIVATE pivot_tap_core pivot_dds)
