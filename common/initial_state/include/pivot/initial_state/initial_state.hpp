#pragma once
// Solving for joint angles and velocities that realise a desired post-impact state
// (x_c, y_c, z_c, L_x, L_y, swing foot on the ground behind, torso upright). The configuration
// is a small nonlinear program solved with Ipopt (exact Jacobians by automatic differentiation
// of the templated model); the velocities then follow from a square linear system.
#include <string>

#include "pivot/model/body_states.hpp"

namespace pivot {

struct PostImpactTargets {
  Eigen::Vector3d com{-0.18, 0.10, 0.70};                // (x_c, y_c, z_c) in the stance frame [m]
  Eigen::Vector2d momentum_per_mass{0.18, 0.70};         // (L_x/m, L_y/m) about the pivot [m^2/s]
  double com_vertical_velocity = 0.0;                    // z_c dot [m/s]
  Eigen::Vector3d swing_foot{-0.39, 0.21, 0.0};          // r_s; x_s is a soft target [m]
  Eigen::Vector3d swing_foot_velocity{0, 0, 0.1};        // dr_s/dt [m/s]
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(kNumQ);  // starting q for the solver
};

struct InitialStateSolution {
  CanonicalState state;
  double constraint_violation = 0;  // max |g(q) - target| after the solve [m or rad]
  double velocity_residual = 0;     // |A qd - b| of the velocity system
  int ipopt_status = 0;
};

// Throws std::runtime_error with the reason if no solution is found.
InitialStateSolution solve_post_impact_state(const BipedModel& model, const PostImpactTargets& targets);

}  // namespace pivot
