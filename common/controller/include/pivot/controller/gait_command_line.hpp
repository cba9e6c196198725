#pragma once
// What a `pivot gait` command line means: the gait parameters in force with some of them
// changed. --speed V sets L_y* and L_y- for the LIP speed V (gait_speed.hpp), applied after
// the other options; each named parameter is set as given.
#include <string>
#include <vector>

#include "pivot/controller/gait_parameters.hpp"

namespace pivot {

// Throws std::invalid_argument with the reason (unknown option, missing or non-finite value,
// a speed out of reach, parameters that fail GaitParameters::validate).
GaitParameters parse_gait_command(const std::vector<std::string>& words, const GaitParameters& in_force, double gravity);
std::string gait_command_usage();

}  // namespace pivot
