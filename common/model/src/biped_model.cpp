#include "pivot/model/biped_model.hpp"

namespace pivot {
namespace {

ChainJoint revolute(JointAxis axis, const Eigen::Vector3d& offset) {
  ChainJoint j;
  j.kind = JointKind::Revolute;
  j.axis = axis;
  j.offset = offset;
  return j;
}
ChainJoint with_body(ChainJoint j, const LinkInertia& li, const Eigen::Vector3d& com) {
  j.mass = li.mass;
  j.inertia = li.inertia;
  j.com = com;
  return j;
}

}  // namespace

BipedModel::BipedModel(const RobotParameters& params) : params_(params), mass_(params.total_mass()) {
  params_.validate();
  const double lt = params_.tibia_length, lf = params_.femur_length, w = params_.hip_half_width;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  pinned_ = {
      revolute(JointAxis::X, zero),                                                                    // q1
      with_body(revolute(JointAxis::Y, zero), params_.tibia(), {0, 0, lt - params_.tibia_com}),        // q2
      with_body(revolute(JointAxis::Y, {0, 0, lt}), params_.femur(), {0, 0, lf - params_.femur_com}),  // q3
      revolute(JointAxis::Y, {0, 0, lf}),                                                              // q4
      with_body(revolute(JointAxis::X, zero), params_.torso(), {0, w, params_.torso_com_height}),      // q5
      revolute(JointAxis::X, {0, 2 * w, 0}),                                                           // q6
      with_body(revolute(JointAxis::Y, zero), params_.femur(), {0, 0, -params_.femur_com}),            // q7
      with_body(revolute(JointAxis::Y, {0, 0, -lf}), params_.tibia(), {0, 0, -params_.tibia_com}),     // q8
  };
  ChainJoint px, py, pz;
  px.kind = py.kind = pz.kind = JointKind::Prismatic;
  px.axis = JointAxis::X;
  py.axis = JointAxis::Y;
  pz.axis = JointAxis::Z;
  floating_ = {px, py, pz, revolute(JointAxis::Z, zero)};
  floating_.insert(floating_.end(), pinned_.begin(), pinned_.end());
}

}  // namespace pivot
