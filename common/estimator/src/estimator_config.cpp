#include "pivot/estimator/estimator_config.hpp"

namespace pivot {

EstimatorConfig load_estimator_config(const YamlReader& e) {
  e.only_keys({"contact_force_on", "min_stance_s", "velocity_cutoff_hz", "sample_rate_hz", "encoder_resolution", "encoder_velocity_std",
               "imu_angle_std", "gyro_std"});
  EstimatorConfig c;
  c.contact_force_on = e.number("contact_force_on", c.contact_force_on);
  c.min_stance_s = e.number("min_stance_s", c.min_stance_s);
  c.velocity_cutoff_hz = e.number("velocity_cutoff_hz", c.velocity_cutoff_hz);
  c.sample_rate_hz = e.number("sample_rate_hz", c.sample_rate_hz);
  c.encoder_resolution = e.number("encoder_resolution", c.encoder_resolution);
  c.encoder_velocity_std = e.number("encoder_velocity_std", c.encoder_velocity_std);
  c.imu_angle_std = e.number("imu_angle_std", c.imu_angle_std);
  c.gyro_std = e.number("gyro_std", c.gyro_std);
  return e.validated(c);
}

}  // namespace pivot
