// The planner service: RobotState -> GaitReference (eqs. 20-30, 34 for the current step).
// Gait parameters can be changed at run time on the GaitParametersCommand topic.
#include <chrono>
#include <cmath>

#include "GaitReference.h"
#include "RobotState.h"
#include "pivot/config/load.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/log.hpp"

using namespace pivot;

namespace {

GaitParameters from_msg(const pivot_msg_GaitParameters& m, GaitParameters base) {
  base.z0 = m.z0; base.x_star = m.x_star; base.yc_d = m.yc_d; base.Ly_star = m.Ly_star; base.Ly_minus = m.Ly_minus;
  base.Lx_d = m.Lx_d; base.rho = m.rho; base.zs_max = m.zs_max; base.u_max = m.u_max;
  return base;
}
pivot_msg_GaitParameters to_msg(const GaitParameters& g) {
  return {g.z0, g.x_star, g.yc_d, g.Ly_star, g.Ly_minus, g.Lx_d, g.rho, g.zs_max, g.u_max};
}

bool state_ok(const pivot_msg_RobotState& s, std::string& why) {
  for (int i = 0; i < kNumQ; ++i)
    if (!std::isfinite(s.q[i]) || !std::isfinite(s.qd[i])) { why = "non-finite q or qd"; return false; }
  if (s.stance != pivot_msg_LEG_RIGHT && s.stance != pivot_msg_LEG_LEFT) { why = "unknown stance leg"; return false; }
  if (!s.valid) { why = "estimate marked invalid"; return false; }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "planner";
  const dds::ServiceArgs args = dds::parse_service_args(argc, argv, "pivot_planner", resolve_config("planner.yaml"));
  dds::install_stop_handlers();
  try {
    const YamlReader cfg = YamlReader::from_file(resolve_config(args.config));
    cfg.only_keys({"service", "robot", "controller"});
    const ServiceSection service = load_service_section(cfg, "planner");
    int domain = service.domain;
    const double status_period = service.status_period_s;
    domain = dds::domain_from_env(args.domain.value_or(domain));
    const BipedModel model(load_robot_parameters(resolve_config(cfg.text("robot", "robot.yaml"))));
    const ControllerConfig cc = load_controller_config(resolve_config(cfg.text("controller", "controller.yaml")));
    GaitPlannerStage planner(model, cc.gait);
    dds::Participant p(domain);
    dds::Topic t_state(p, &pivot_msg_RobotState_desc, "RobotState", dds::qos::stream());
    dds::Topic t_ref(p, &pivot_msg_GaitReference_desc, "GaitReference", dds::qos::stream());
    dds::Topic t_params(p, &pivot_msg_GaitParameters_desc, "GaitParametersCommand", dds::qos::command());
    dds::Reader<pivot_msg_RobotState> states(p, t_state, dds::qos::stream_history(16));
    dds::Reader<pivot_msg_GaitParameters> params(p, t_params, dds::qos::command());
    dds::Writer<pivot_msg_GaitReference> refs(p, t_ref, dds::qos::stream());
    dds::StatusPublisher status(p, "planner", status_period);
    dds::ServiceCounters counters;
    log::info("running on domain ", domain, ": RobotState -> GaitReference");
    const auto start = std::chrono::steady_clock::now();
    bool running = false;
    while (!dds::stop_requested()) {
      if (args.max_seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(args.max_seconds)) break;
      status.tick(running ? pivot_msg_STATE_RUNNING : pivot_msg_STATE_READY, counters);
      while (auto m = params.take()) {
        ++counters.messages_in;
        try {
          const GaitParameters g = from_msg(*m, planner.gait());
          planner.set_gait(g);
          log::info("gait parameters changed: z0 ", g.z0, " x* ", g.x_star, " yc_d ", g.yc_d, " Ly* ", g.Ly_star, " Ly- ",
                    g.Ly_minus, " Lx_d ", g.Lx_d, " rho ", g.rho, " zs_max ", g.zs_max, " u_max ", g.u_max);
        } catch (const std::invalid_argument& e) {
          ++counters.rejected;
          status.set_error(std::string("rejected gait parameters: ") + e.what());
          log::warn("rejected gait parameters: ", e.what());
        }
      }
      if (!states.wait(std::chrono::milliseconds(50))) continue;
      while (auto s = states.take()) {
        ++counters.messages_in;
        std::string why;
        if (!state_ok(*s, why)) {
          ++counters.rejected;
          status.set_error("RobotState " + std::to_string(s->sensor_seq) + " rejected: " + why);
          log::warn("RobotState ", s->sensor_seq, " rejected: ", why);
          continue;
        }
        const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s->q, kNumQ);
        const Eigen::VectorXd qd = Eigen::Map<const Eigen::VectorXd>(s->qd, kNumQ);
        const GaitPlan plan = planner.update(s->step_index, q, qd);
        pivot_msg_GaitReference r{};
        r.sensor_seq = s->sensor_seq;
        r.stamp_ns = s->stamp_ns;
        r.step_index = s->step_index;
        r.stance = s->stance;
        r.time_to_impact = plan.T;
        r.xL_minus = plan.xL_minus;
        r.yL_minus = plan.yL_minus;
        r.Lx_minus = plan.lx_minus;
        r.yc_star = plan.yc_star;
        r.xs_target = plan.xs_target;
        r.ys_target = plan.ys_target;
        r.zc_dot_target = plan.zc_dot_target;
        r.xc_plus = plan.xc_plus;
        for (int i = 0; i < 2; ++i) { r.kx[i] = plan.xs_d.k[i]; r.ky[i] = plan.ys_d.k[i]; }
        for (int i = 0; i < 3; ++i) r.kz[i] = plan.zs_d.k[i];
        for (int i = 0; i < 4; ++i) r.kc[i] = plan.zc_d.k[i];
        r.params = to_msg(planner.gait());
        refs.write(r);
        ++counters.messages_out;
        ++counters.loops;
        running = true;
      }
    }
    status.tick(pivot_msg_STATE_STOPPING, counters, true);
    log::info("stopped after ", counters.loops, " references");
    return 0;
  } catch (const ConfigError& e) {
    log::error("configuration error: ", e.what());
    return 3;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return 1;
  }
}
