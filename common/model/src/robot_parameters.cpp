#include "pivot/model/robot_parameters.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pivot {
namespace {

LinkInertia uniform_cylinder(double m, double r, double l) {
  LinkInertia li;
  li.mass = m;
  const double t = m * (3 * r * r + l * l) / 12.0;
  li.inertia = Eigen::Vector3d(t, t, m * r * r / 2.0).asDiagonal();
  return li;
}

void require_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0)
    throw std::invalid_argument(std::string("robot parameter '") + name + "' must be a positive finite number, got " + std::to_string(v));
}

}  // namespace

LinkInertia RobotParameters::torso() const {
  LinkInertia li;
  li.mass = torso_mass;
  const double a = torso_box.x(), b = torso_box.y(), c = torso_box.z();
  li.inertia = Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b).asDiagonal();
  li.inertia *= torso_mass / 12.0;
  return li;
}
LinkInertia RobotParameters::femur() const { return uniform_cylinder(femur_mass, femur_radius, femur_length); }
LinkInertia RobotParameters::tibia() const { return uniform_cylinder(tibia_mass, tibia_radius, tibia_length); }

void RobotParameters::validate() const {
  require_positive(torso_mass, "torso.mass");
  require_positive(torso_box.x(), "torso.box[0]");
  require_positive(torso_box.y(), "torso.box[1]");
  require_positive(torso_box.z(), "torso.box[2]");
  require_positive(hip_half_width, "hip_half_width");
  require_positive(femur_mass, "femur.mass");
  require_positive(femur_length, "femur.length");
  require_positive(femur_radius, "femur.radius");
  require_positive(tibia_mass, "tibia.mass");
  require_positive(tibia_length, "tibia.length");
  require_positive(tibia_radius, "tibia.radius");
  require_positive(torque_limit, "torque_limit");
  require_positive(gravity, "gravity");
  if (!std::isfinite(torso_com_height)) throw std::invalid_argument("robot parameter 'torso.com_height' must be finite");
  if (!(femur_com > 0 && femur_com < femur_length))
    throw std::invalid_argument("robot parameter 'femur.com' must lie inside the femur (0 < com < length)");
  if (!(tibia_com > 0 && tibia_com < tibia_length))
    throw std::invalid_argument("robot parameter 'tibia.com' must lie inside the tibia (0 < com < length)");
}

}  // namespace pivot
