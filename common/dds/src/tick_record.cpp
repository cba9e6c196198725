#include "pivot/dds/tick_record.hpp"

#include <cmath>

#include "pivot/dds/convert.hpp"
#include "pivot/sim/run_statistics.hpp"

namespace pivot::dds {
namespace {
Eigen::Vector3d vec(const pivot_msg_Vector3& v) { return {v.x, v.y, v.z}; }
}  // namespace

bool finite_truth(const pivot_msg_GroundTruth& g) {
  bool ok = std::isfinite(g.sim_time);
  for (int i = 0; i < kNumQ; ++i) ok = ok && std::isfinite(g.q[i]) && std::isfinite(g.qd[i]);
  for (int i = 0; i < kNumActuated; ++i) ok = ok && std::isfinite(g.applied_torque[i]);
  for (const auto* v : {&g.com_stance, &g.com_velocity_stance, &g.angular_momentum, &g.pivot_force, &g.pivot_position})
    ok = ok && std::isfinite(v->x) && std::isfinite(v->y) && std::isfinite(v->z);
  return ok && std::isfinite(g.stance_heading);
}

TickRecord tick_record(const pivot_msg_GroundTruth& g, const pivot_msg_GaitReference* ref, const BipedModel& model) {
  TickRecord r;
  r.t = g.sim_time;
  r.step = g.step_index;
  r.stance = leg_from_msg(g.stance);
  for (int i = 0; i < kNumQ; ++i) {
    r.state.q(i) = g.q[i];
    r.state.qd(i) = g.qd[i];
  }
  r.com = vec(g.com_stance);
  r.com_vel = vec(g.com_velocity_stance);
  r.L = vec(g.angular_momentum);
  r.pivot_force = vec(g.pivot_force);
  for (int i = 0; i < 2; ++i) {
    r.feet[i].contact = g.feet[i].contact;
    r.feet[i].force = vec(g.feet[i].force);
    r.feet[i].velocity = vec(g.feet[i].velocity);
    r.feet[i].yaw_moment = g.feet[i].yaw_moment;
    r.feet[i].normal = vec(g.feet[i].normal);
  }
  JointVector phys;
  for (int i = 0; i < kNumActuated; ++i) phys(i) = g.applied_torque[i];
  r.u = actuated_from_physical(phys, r.stance);
  if (ref) {
    r.control.plan.T = ref->time_to_impact;
    r.control.plan.xL_minus = ref->xL_minus;
    r.control.plan.yL_minus = ref->yL_minus;
    r.control.plan.yc_star = ref->yc_star;
    r.control.plan.zc_dot_target = ref->zc_dot_target;
  }
  StanceFrame f;
  f.stance = r.stance;
  f.origin = vec(g.pivot_position);
  f.heading = g.stance_heading;
  r.figure = figure_points(model, f, r.state.q);
  return r;
}

}  // namespace pivot::dds
