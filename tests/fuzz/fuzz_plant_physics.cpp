// libFuzzer: plant.yaml's `physics:` section (contact, friction, fall checks, sensor noise) and a
// noise file (deploy/config/noise/) as the plants and pivot sim read them. Anything may be
// refused with a ConfigError; nothing may crash, hang or escape as another exception. A config
// that loads is valid (PlantConfig::validate holds) and its noise values are finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "pivot/plant/plant_config_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pivot;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const PlantConfig c = load_plant_config(YamlReader::from_string(text, "plant.yaml physics"));
    try {
      c.validate();
    } catch (const std::invalid_argument&) {
      std::abort();  // a loaded config is a valid one
    }
  } catch (const ConfigError&) {}
  try {
    const SensorNoise n = load_sensor_noise(YamlReader::from_string(text, "noise file"));
    PlantConfig c;
    c.noise = n;
    try {
      c.validate();
    } catch (const std::invalid_argument&) {
      return 0;  // out of range: set_noise_file refuses it with a ConfigError
    }
    if (!std::isfinite(n.gyro_std + n.accel_std + n.orientation_std + n.orientation_bias + n.encoder_resolution)) std::abort();
  } catch (const ConfigError&) {}
  return 0;
}
