#pragma once
// Walking speed as a gait parameter (pivot gait --speed). On the angular-momentum LIP of
// [PA eq. 8] a step runs from x_c+ = x* to x_L- [PA eq. 25] in T [PA eq. 24], and the next step
// starts at x* again, so the LIP's speed is (x_L- - x*) / T. A speed is asked for by scaling
// L_y* and L_y- together (their ratio, x* and z0 kept): a faster walk is more momentum through
// the same post-impact position.
#include "pivot/controller/gait_parameters.hpp"

namespace pivot {

// (x_L- - x*) / T on the LIP of z0 [m/s]; NaN where L_y- cannot be reached from (x*, L_y*).
double lip_speed(const GaitParameters& g, double gravity);

// g with L_y* and L_y- scaled by one factor so that lip_speed = speed. Throws
// std::invalid_argument when no factor in (0.1, 4) gives that speed.
GaitParameters with_lip_speed(GaitParameters g, double speed, double gravity);

}  // namespace pivot
