// The planner service: RobotState -> GaitReference ([PA eq. 20] [PA eq. 21] [PA eq. 22] [PA eq. 23] [PA eq. 24] [PA eq. 25] [PA eq. 26] [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30] [PA eq. 34] for the current step).
// Gait parameters can be changed at run time on the GaitParametersCommand topic.
#include "planner_component.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "GaitReference.h"
#include "RobotState.h"
#include "pivot/config/service_section.hpp"
#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/stream/sequence_gaps.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/fault_switch.hpp"
#include "pivot/dds/input_pump.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/log.hpp"
#include "pivot/log_throttle.hpp"

using namespace pivot;

namespace {
constexpr int kMaxParameterChangesPerCycle = 8;
}  // namespace

namespace pivot::services {

const dds::ServiceSpec& planner_spec() {
  static const dds::ServiceSpec spec{"planner", "planner.yaml", "RobotState -> GaitReference (the plan of the current step).", {}};
  return spec;
}

int run_planner(const dds::ServiceArgs& args) {
  const YamlReader cfg = YamlReader::from_file(args.config);
  cfg.only_keys({"service", "robot", "controller"});
  const ServiceSection service = load_service_section(cfg, "planner");
  const int domain = dds::domain_from_env(args.domain.value_or(service.domain));
  const BipedModel model(load_robot_parameters(resolve_config(cfg.text("robot", "robot.yaml"))));
  const std::string controller_file = service_controller(cfg);
  const ControllerConfig cc = load_controller_config(controller_file);
  log::info("controller ", controller_file);
  GaitPlannerStage planner(model, cc.gait);
  dds::place_service(service.placement, FifoAt::Later);  // SCHED_FIFO once started: enter_realtime below
  dds::Participant p(domain);
  dds::Topic t_state(p, &pivot_msg_RobotState_desc, lane_topic("RobotState", service.lane), dds::qos::stream());
  dds::Topic t_ref(p, &pivot_msg_GaitReference_desc, lane_topic("GaitReference", service.lane), dds::qos::stream());
  dds::Topic t_params(p, &pivot_msg_GaitParameters_desc, "GaitParametersCommand", dds::qos::command());
  dds::Reader<pivot_msg_RobotState> states(p, t_state, dds::qos::stream_history(16));
  dds::Reader<pivot_msg_GaitParameters> params(p, t_params, dds::qos::command_reader());
  dds::Writer<pivot_msg_GaitReference> refs(p, t_ref, dds::qos::stream());
  dds::StatusPublisher status(p, service.name, service.status_period_s);
  dds::ServiceCounters counters;
  bool running = false;
  // Every RobotState taken: one plan each (about a microsecond), never blocks.
  SequenceGaps input_seq;  // RobotState samples never received
  auto on_states = [&] {
    while (auto s = states.take()) {
      const std::int64_t taken_ns = dds::wall_ns();
      ++counters.messages_in;
      input_seq.add(s->sensor_seq);
      counters.inputs_lost = input_seq.lost();
      if (const auto why = dds::robot_state_problem(*s)) {
        ++counters.rejected;
        status.set_error("RobotState " + std::to_string(s->sensor_seq) + " rejected: " + *why);
        log::warn("RobotState ", s->sensor_seq, " rejected: ", *why);
        continue;
      }
      const RobotStateSample r = dds::from_msg(*s);
      const GaitPlan plan = planner.update(r.stamp_ns * 1e-9, r.step_index, r.q, r.qd);
      const GaitReferenceSample ref{r.sensor_seq, r.stamp_ns, r.step_index, r.stance, plan, planner.gait(), planner.step_start()};
      pivot_msg_GaitReference msg = dds::to_msg(ref);
      msg.input_taken_ns = taken_ns;
      if (dds::with_injected_fault(msg)) refs.write(msg);  // pivot fault planner garbage|mute
      ++counters.messages_out;
      ++counters.loops;
      running = true;
    }
  };
  dds::InputPump inputs(p, service.delivery, on_states);
  inputs.attach(states);
  dds::enter_realtime(service.placement);
  log::info("running on domain ", domain, ": RobotState -> GaitReference (", input_delivery_name(service.delivery), " delivery)");
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t params_rejected = 0;
  log::Throttle throttle;
  while (!dds::stop_requested()) {
    if (args.max_seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(args.max_seconds)) break;
    inputs.pump(std::chrono::milliseconds(10));  // RobotState: in the handler (listener: meanwhile)
    const auto lock = inputs.lock();
    counters.rejected += dds::rejected_samples(params.get()) - std::exchange(params_rejected, dds::rejected_samples(params.get()));
    status.tick(running ? pivot_msg_STATE_RUNNING : pivot_msg_STATE_READY, counters);
    // At most kMaxParameterChangesPerCycle changes per cycle; the rest of what is queued is
    // refused as a flood (counted), so the bounded queue never holds up the receive thread
    // that also delivers RobotState.
    for (int n = 0; auto m = params.take(); ++n) {
      ++counters.messages_in;
      if (n >= kMaxParameterChangesPerCycle) {
        ++counters.rejected;
        if (throttle.admit("flood", dds::steady_seconds()))
          log::warn("rejected gait parameters: more than ", kMaxParameterChangesPerCycle, " in one cycle (a flood?)");
        continue;
      }
      try {
        const GaitParameters g = dds::from_msg(*m, planner.gait());
        planner.set_gait(g);
        log::info("gait parameters changed: z0 ", g.z0, " x* ", g.x_star, " yc_d ", g.yc_d, " Ly* ", g.Ly_star, " Ly- ", g.Ly_minus,
                  " Lx_d ", g.Lx_d, " rho ", g.rho, " zs_max ", g.zs_max, " u_max ", g.u_max);
      } catch (const std::invalid_argument& e) {
        ++counters.rejected;
        status.set_error(std::string("rejected gait parameters: ") + e.what());
        if (throttle.admit("params", dds::steady_seconds())) log::warn("rejected gait parameters: ", e.what());
      }
    }
  }
  const auto lock = inputs.lock();
  status.tick(pivot_msg_STATE_STOPPING, counters, true);
  log::info("stopped after ", counters.loops, " references (", input_seq.lost(), " RobotState samples never received)");
  return 0;
}

}  // namespace pivot::services
