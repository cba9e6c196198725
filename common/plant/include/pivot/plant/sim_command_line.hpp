#pragma once
// What a SimControl command line means (pivot push / pause / resume / reset / clock): the words
// a user types, turned into the SimControlSample the plant's SimControlHandler carries out.
// Pure: no DDS. Throws std::invalid_argument with a message naming what is wrong.
//
//   push --force X,Y,Z --duration S [--body torso|right_femur|right_tibia|left_femur|left_tibia]
//        a force [N] at the body's COM, world frame, for S seconds (default body: torso)
//   pause | resume
//   reset [INITIAL_STATE]      (none: the plant's current initial state)
//   clock realtime|lockstep
//
// Behaviour (tests/plant/sim_command_line_test.cpp): every number must be finite and complete
// ("3x" is refused), the duration >= 0, the force three numbers; unknown words, bodies and
// flags are refused; the plant's own limits (force, duration) are checked by the plant.
#include <string>
#include <vector>

#include "pivot/plant/sim_control.hpp"

namespace pivot {

SimControlSample parse_sim_command(const std::vector<std::string>& words);
std::string sim_command_usage();

}  // namespace pivot
