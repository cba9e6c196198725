#include "pivot/controller/mpc_service_config.hpp"

#include <cstdlib>
#include <stdexcept>

#include "pivot/controller/controller_config_loader.hpp"

namespace pivot {

ReferencePairing parse_reference_pairing(const std::string& text) {
  if (text == "same_sample") return ReferencePairing::SameSample;
  if (text == "previous_sample") return ReferencePairing::PreviousSample;
  if (text == "step_start") return ReferencePairing::StepStart;
  throw std::invalid_argument("reference_pairing must be same_sample, step_start or previous_sample, not '" + text + "'");
}

const char* reference_pairing_name(ReferencePairing p) {
  switch (p) {
    case ReferencePairing::SameSample: return "same_sample";
    case ReferencePairing::PreviousSample: return "previous_sample";
    case ReferencePairing::StepStart: return "step_start";
  }
  return "?";
}

MpcServiceConfig load_mpc_service_config(const std::string& path) {
  const YamlReader cfg = YamlReader::from_file(path);
  cfg.only_keys({"service", "robot", "controller", "reference_timeout_s", "damping_gain", "async_qp", "ownership_strength",
                 "liveliness_lease_s", "reference_pairing", "impact_anticipation_s"});
  MpcServiceConfig c;
  c.service = load_service_section(cfg, "mpc");
  c.reference_timeout_s = cfg.number("reference_timeout_s", c.reference_timeout_s);
  c.damping_gain = cfg.number("damping_gain", c.damping_gain);
  if (c.reference_timeout_s <= 0) cfg.fail("reference_timeout_s", "must be > 0");
  if (c.damping_gain < 0) cfg.fail("damping_gain", "must be >= 0");
  c.ownership_strength = static_cast<std::int32_t>(cfg.integer("ownership_strength", c.ownership_strength));
  c.liveliness_lease_s = cfg.number("liveliness_lease_s", c.liveliness_lease_s);
  if (!(c.liveliness_lease_s > 0 && c.liveliness_lease_s <= 10)) cfg.fail("liveliness_lease_s", "must be in (0, 10] s");
  c.impact_anticipation_s = cfg.number("impact_anticipation_s", c.impact_anticipation_s);
  if (!(c.impact_anticipation_s >= 0 && c.impact_anticipation_s <= 0.02)) cfg.fail("impact_anticipation_s", "must be in [0, 0.02] s");
  try {
    c.reference_pairing = parse_reference_pairing(cfg.text("reference_pairing", "same_sample"));
    if (const char* e = std::getenv("PIVOT_REFERENCE_PAIRING"); e && *e) c.reference_pairing = parse_reference_pairing(e);
  } catch (const std::invalid_argument& e) {
    cfg.fail("reference_pairing", e.what());
  }
  c.robot = resolve_config(cfg.text("robot", "robot.yaml"));
  c.controller_file = service_controller(cfg);
  c.controller = load_controller_config(c.controller_file);
  c.controller.async_qp = cfg.boolean("async_qp", c.controller.async_qp);
  return c;
}

}  // namespace pivot
