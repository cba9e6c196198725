#include "pivot/plant/plant_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pivot {
namespace {
void check(bool ok, const char* field, const char* rule, double v) {
  if (!ok || !std::isfinite(v))
    throw std::invalid_argument(std::string("plant config '") + field + "' " + rule + ", got " + std::to_string(v));
}
}  // namespace

const char* contact_model_name(ContactModel c) { return c == ContactModel::Pinned ? "pinned" : "frictional"; }

void PlantConfig::validate() const {
  check(physics_rate_hz >= 100 && physics_rate_hz <= 100000, "physics_rate_hz", "must be in [100, 100000]", physics_rate_hz);
  check(impact_substep_s > 0 && impact_substep_s <= 1e-4, "impact_substep_s", "must be in (0, 1e-4]", impact_substep_s);
  check(friction_coefficient > 0, "friction_coefficient", "must be > 0", friction_coefficient);
  check(foot_radius > 0 && foot_radius <= 0.1, "foot_radius", "must be in (0, 0.1] m", foot_radius);
  check(patch_radius >= 0 && patch_radius <= 0.2, "patch_radius", "must be in [0, 0.2] m", patch_radius);
  check(contact_stiffness > 0, "contact_stiffness", "must be > 0", contact_stiffness);
  check(contact_damping >= 0, "contact_damping", "must be >= 0", contact_damping);
  check(touchdown_force > 0, "touchdown_force", "must be > 0", touchdown_force);
  check(lift_height >= 0 && lift_height < 0.2, "lift_height", "must be in [0, 0.2)", lift_height);
  check(scuff_depth > 0 && scuff_depth < 0.2, "scuff_depth", "must be in (0, 0.2)", scuff_depth);
  check(min_torso_height > 0, "min_torso_height", "must be > 0", min_torso_height);
  check(erp > 0 && erp <= 1, "erp", "must be in (0, 1]", erp);
  check(cfm >= 0 && cfm < 1, "cfm", "must be in [0, 1)", cfm);
  check(noise.encoder_resolution >= 0, "noise.encoder_resolution", "must be >= 0", noise.encoder_resolution);
  check(noise.encoder_velocity_std >= 0, "noise.encoder_velocity_std", "must be >= 0", noise.encoder_velocity_std);
  check(noise.gyro_std >= 0, "noise.gyro_std", "must be >= 0", noise.gyro_std);
  check(noise.accel_std >= 0, "noise.accel_std", "must be >= 0", noise.accel_std);
  check(noise.torque_std >= 0, "noise.torque_std", "must be >= 0", noise.torque_std);
  check(true, "noise.gyro_bias", "must be finite", noise.gyro_bias);
  check(true, "noise.accel_bias", "must be finite", noise.accel_bias);
  check(noise.orientation_std >= 0 && noise.orientation_std <= 0.5, "noise.orientation_std", "must be within 0..0.5 rad",
        noise.orientation_std);
  check(std::abs(noise.orientation_bias) <= 0.5, "noise.orientation_bias", "must be within -0.5..0.5 rad", noise.orientation_bias);
  terrain.validate();
  if (!terrain.flat() && contact == ContactModel::Pinned)
    throw std::invalid_argument(
        "plant config: a terrain with slopes, steps or rough ground needs contact: frictional (the pin has no ground)");
}

}  // namespace pivot
