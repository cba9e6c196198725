#pragma once
// The `service:` section every service's config file has (name, DDS domain, heartbeat period).
#include <string>

#include "pivot/config/yaml_reader.hpp"

namespace pivot {

struct ServiceSection {
  std::string name;
  int domain = 0;
  double status_period_s = 0.5;
};
ServiceSection load_service_section(const YamlReader& config, const std::string& default_name);

}  // namespace pivot
