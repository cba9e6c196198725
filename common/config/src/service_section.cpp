#include "pivot/config/service_section.hpp"

namespace pivot {

ServiceSection load_service_section(const YamlReader& config, const std::string& default_name) {
  ServiceSection out;
  out.name = default_name;
  if (!config.has("service")) return out;
  const YamlReader s = config.child("service");
  s.only_keys({"name", "domain", "status_period_s"});
  out.name = s.text("name", out.name);
  out.domain = static_cast<int>(s.integer("domain", out.domain));
  out.status_period_s = s.number("status_period_s", out.status_period_s);
  if (out.status_period_s <= 0) s.fail("status_period_s", "must be > 0");
  if (out.domain < 0 || out.domain > 232) s.fail("domain", "must be 0..232");
  return out;
}

}  // namespace pivot
