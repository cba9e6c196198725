# Where a service runs: cores, SCHED_FIFO, locked memory (Linux system calls only).
add_library(pivot_realtime src/cpu_placement.cpp src/idle_poller.cpp)
find_package(Threads REQUIRED)
target_link_libraries(pivot_realtime PUBLIC Threads::Threads)
target_include_directories(pivot_realtime PUBLIC include)
target_link_libraries(pivot_realtime PUBLIC pivot_yaml)
