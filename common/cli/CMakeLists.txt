# The command line of every Pivot program: CLI11 (Debian's libcli11-dev) with one exit-code rule
# (0 after --help, 2 after a bad command line) and the value checks CLI11 leaves out (finite
# numbers); and the one mapping of a program's errors to its exit codes (program_main.hpp).
add_library(pivot_cli src/command_line.cpp src/program_main.cpp)
target_include_directories(pivot_cli PUBLIC include)
target_link_libraries(pivot_cli PUBLIC CLI11::CLI11 PRIVATE pivot_yaml pivot_log)
