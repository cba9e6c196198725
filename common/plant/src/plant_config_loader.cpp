#include "pivot/plant/plant_config_loader.hpp"

#include <filesystem>

#include "pivot/terrain/terrain_loader.hpp"

namespace pivot {

PlantConfig load_plant_config(const YamlReader& r) {
  r.only_keys({"contact", "foot_radius", "patch_radius", "contact_stiffness", "contact_damping", "touchdown_force", "physics_rate_hz",
               "impact_substep_s", "friction_coefficient", "lift_height", "scuff_depth", "min_torso_height", "exact_impact_time", "erp",
               "cfm", "noise"});
  PlantConfig c;
  const std::string contact = r.text("contact", contact_model_name(c.contact));
  if (contact == "pinned")
    c.contact = ContactModel::Pinned;
  else if (contact == "frictional")
    c.contact = ContactModel::Frictional;
  else
    r.fail("contact", "must be pinned or frictional, not '" + contact + "'");
  c.foot_radius = r.number("foot_radius", c.foot_radius);
  c.patch_radius = r.number("patch_radius", c.patch_radius);
  c.contact_stiffness = r.number("contact_stiffness", c.contact_stiffness);
  c.contact_damping = r.number("contact_damping", c.contact_damping);
  c.touchdown_force = r.number("touchdown_force", c.touchdown_force);
  c.physics_rate_hz = r.number("physics_rate_hz", c.physics_rate_hz);
  c.impact_substep_s = r.number("impact_substep_s", c.impact_substep_s);
  c.friction_coefficient = r.number("friction_coefficient", c.friction_coefficient);
  c.lift_height = r.number("lift_height", c.lift_height);
  c.scuff_depth = r.number("scuff_depth", c.scuff_depth);
  c.min_torso_height = r.number("min_torso_height", c.min_torso_height);
  c.exact_impact_time = r.boolean("exact_impact_time", c.exact_impact_time);
  c.erp = r.number("erp", c.erp);
  c.cfm = r.number("cfm", c.cfm);
  if (r.has("noise")) c.noise = load_sensor_noise(r.child("noise"));
  return r.validated(c);
}

SensorNoise load_sensor_noise(const YamlReader& n) {
  n.only_keys({"encoder_resolution", "encoder_velocity_std", "gyro_std", "gyro_bias", "accel_std", "accel_bias", "torque_std",
               "orientation_std", "orientation_bias", "seed"});
  SensorNoise s;
  s.encoder_resolution = n.number("encoder_resolution", 0);
  s.encoder_velocity_std = n.number("encoder_velocity_std", 0);
  s.gyro_std = n.number("gyro_std", 0);
  s.gyro_bias = n.number("gyro_bias", 0);
  s.accel_std = n.number("accel_std", 0);
  s.accel_bias = n.number("accel_bias", 0);
  s.torque_std = n.number("torque_std", 0);
  s.orientation_std = n.number("orientation_std", 0);
  s.orientation_bias = n.number("orientation_bias", 0);
  s.seed = static_cast<std::uint64_t>(n.integer("seed", 1));
  return s;
}

void set_noise_file(PlantConfig& c, const std::string& path) {
  c.noise = load_sensor_noise(YamlReader::from_file(path));
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

void set_terrain_file(PlantConfig& c, const std::string& path) {
  c.terrain = load_terrain_file(path);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

std::string plant_terrain_path(const YamlReader& plant_file, const std::string& plant_path) {
  if (!plant_file.has("terrain")) return "";
  const std::filesystem::path p = plant_file.text("terrain");
  return p.is_absolute() ? p.string() : (std::filesystem::path(plant_path).parent_path() / p).string();
}

}  // namespace pivot
