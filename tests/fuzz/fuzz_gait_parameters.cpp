// libFuzzer: controller.yaml's `gait:` section (the step planners: the paper's trigger, step
// adaptation, late touchdown, ALIP foot placement) as every controller file is read. Anything may
// be refused with a ConfigError; nothing may crash, hang or escape as another exception. Gait
// parameters that load are valid (GaitParameters::validate holds), and with a nominal orbit
// (validate_orbit, which the planner stage requires) the plan of a state on it is finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "pivot/controller/gait_parameters_loader.hpp"
#include "pivot/controller/gait_planner.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pivot;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const GaitParameters g = load_gait_parameters(YamlReader::from_string(text, "controller.yaml gait"));
    try {
      g.validate();
    } catch (const std::invalid_argument&) {
      std::abort();  // loaded parameters are valid ones
    }
    try {
      g.validate_orbit(9.81);
    } catch (const std::invalid_argument&) {
      return 0;  // no nominal orbit: the planner stage refuses them (GaitPlannerStage)
    }
    PlannerState s{g.x_star, g.yc_d, 0.2, g.Ly_star};
    s.t = 0.05;
    const GaitPlan p = plan_step(g, 9.81, StepStart{.xc_plus = g.x_star, .xs_plus = -0.39, .ys_plus = 0.21}, s);
    if (!std::isfinite(p.T + p.xs_target + p.ys_target + p.zc_dot_target + p.x_end)) std::abort();
  } catch (const ConfigError&) {}
  return 0;
}
