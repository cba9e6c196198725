# Helpers on numbered message streams, no DDS: which samples of an input never arrived
# (SequenceGaps) and what a stage answers a re-published sample (AnswerCache).
add_library(pivot_stream INTERFACE)
target_include_directories(pivot_stream INTERFACE include)
