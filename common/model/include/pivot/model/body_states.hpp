#pragma once
// World-frame states of the five physical links and their conversion to and from the paper's
// canonical coordinates (q, qd) in a StanceFrame. This is the one bridge between the model and
// anything that holds bodies in the world (the ODE plant, the estimator, the impact map).
#include <array>

#include "pivot/model/biped_model.hpp"
#include "pivot/model/stance_frame.hpp"

namespace pivot {

// Physical links, in the order used by messages (GroundTruth.links).
enum PhysicalLink : int { kPhysTorso = 0, kPhysRightFemur = 1, kPhysRightTibia = 2, kPhysLeftFemur = 3, kPhysLeftTibia = 4 };
const char* physical_link_name(int link);

struct BodyState {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // body frame -> world
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      // COM, world
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      // COM velocity, world
  Eigen::Vector3d w = Eigen::Vector3d::Zero();      // angular velocity, world
};
using RobotBodies = std::array<BodyState, kNumLinks>;  // indexed by PhysicalLink

// Physical link that plays canonical link `l` when `stance` is the stance leg.
int physical_link(int canonical_link, Leg stance);

struct CanonicalState {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNumQ);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(kNumQ);
};

// Forward kinematics of (q, qd) in `frame` to world bodies.
RobotBodies bodies_from_state(const BipedModel& model, const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
// Canonical links (stance-frame R, COM, omega, v) mapped to the world through `frame`.
RobotBodies bodies_from_links(const StanceFrame& frame, const LinkPoses<double>& poses, const LinkTwists<double>& twists);
// The paper's q, qd of world bodies in `frame` (uses link orientations and angular velocities).
CanonicalState state_from_bodies(const StanceFrame& frame, const RobotBodies& bodies);
// World position of a leg's point foot.
Eigen::Vector3d foot_position(const BipedModel& model, const RobotBodies& bodies, Leg leg);
Eigen::Vector3d foot_velocity(const BipedModel& model, const RobotBodies& bodies, Leg leg);
// Stance frame at `leg`'s foot: origin at the foot, heading chosen so the frame's x axis is
// horizontal and perpendicular to the tibia's y axis, which makes the tibia's orientation
// exactly Rx(q1) Ry(q2) (no yaw) in that frame.
StanceFrame frame_at_foot(const BipedModel& model, const RobotBodies& bodies, Leg leg);

}  // namespace pivot
