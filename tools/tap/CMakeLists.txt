# pivot_tap: the stack's own DDS tool (list, echo, hz, pub, record, replay, export); works on any
# topic of the domain from the XTypes type information its writers publish (pivot_dds_tap).
add_executable(pivot_tap pivot_tap.cpp)
target_link_libraries(pivot_tap PRIVATE pivot_dds_tap)
