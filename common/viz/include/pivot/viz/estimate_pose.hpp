#pragma once
// On hardware there is no ground truth: the view shows the estimated state (RobotState) in the
// stance frame, its origin at the stance foot, the bodies placed by the model's kinematics.
#include "pivot/model/biped_model.hpp"
#include "pivot/model/robot_state.hpp"
#include "pivot/plant/ground_truth.hpp"

namespace pivot::viz {

// A GroundTruthSample with what an estimate gives (bodies, COM, momentum, stance, step); the
// rest (torques, forces) zero.
GroundTruthSample pose_from_estimate(const BipedModel& model, const RobotStateSample& s);

}  // namespace pivot::viz
