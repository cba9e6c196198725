# Latency and timing statistics, no DDS: streaming percentiles (StreamingQuantiles) and the
# per-hop timing of a command's way through the stack (HopTiming).
add_library(pivot_latency INTERFACE)
target_include_directories(pivot_latency INTERFACE include)
