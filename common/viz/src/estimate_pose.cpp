#include "pivot/viz/estimate_pose.hpp"

#include "pivot/model/body_states.hpp"

namespace pivot::viz {

GroundTruthSample pose_from_estimate(const BipedModel& model, const RobotStateSample& s) {
  GroundTruthSample g;
  g.seq = s.sensor_seq;
  g.stamp_ns = s.stamp_ns;
  g.stance = s.stance;
  g.step_index = s.step_index;
  g.frame.stance = s.stance;
  g.state.q = s.q;
  g.state.qd = s.qd;
  g.bodies = bodies_from_state(model, g.frame, s.q, s.qd);
  g.com_stance = s.com;
  g.com = g.frame.point_to_world(s.com);
  g.com_velocity_stance = s.com_velocity;
  g.com_velocity = g.frame.vector_to_world(s.com_velocity);
  g.angular_momentum = s.angular_momentum;
  return g;
}

}  // namespace pivot::viz
