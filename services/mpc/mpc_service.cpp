// The MPC service: RobotState + GaitReference -> JointCommand (+ MpcDiagnostics). Wiring: the
// join pairs each state with its reference (state_reference_join.hpp), the responder decides
// the answer (mpc_responder.hpp: torque, or damping for a missing, stale or bad input).
#include "mpc_component.hpp"

#include <chrono>
#include <optional>

#include "GaitReference.h"
#include "JointCommand.h"
#include "MpcDiagnostics.h"
#include "RobotState.h"
#include "pivot/controller/mpc_responder.hpp"
#include "pivot/controller/mpc_service_config.hpp"
#include "pivot/controller/state_reference_join.hpp"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/fault_switch.hpp"
#include "pivot/dds/input_pump.hpp"
#include "pivot/dds/authority.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/log.hpp"
#include "pivot/stream/sequence_gaps.hpp"
#include "pivot/model/robot_parameters_config.hpp"

using namespace pivot;

namespace pivot::services {

const dds::ServiceSpec& mpc_spec() {
  static const dds::ServiceSpec spec{"mpc", "mpc.yaml", "RobotState + GaitReference -> JointCommand (+ MpcDiagnostics).", {}};
  return spec;
}

int run_mpc(const dds::ServiceArgs& args) {
  const MpcServiceConfig cfg = load_mpc_service_config(args.config);
  const int domain = dds::domain_from_env(args.domain.value_or(cfg.service.domain));
  const std::string& name = cfg.service.name;
  const double lease = cfg.liveliness_lease_s;
  const BipedModel model(load_robot_parameters(cfg.robot));
  const ControllerConfig& cc = cfg.controller;
  log::info("controller ", cfg.controller_file);
  if (cc.async_qp) log::info("asynchronous QP: closed form at once, Ipopt in a worker thread when a bound binds");
  if (cc.exact_lie_derivatives)
    log::warn("controller.yaml asks for exact Lie derivatives; the service uses the planner's published (frozen) coefficients");
  dds::place_service(cfg.service.placement, FifoAt::Later);  // SCHED_FIFO once started: enter_realtime below
  dds::Participant p(domain);
  dds::Topic t_state(p, &pivot_msg_RobotState_desc, lane_topic("RobotState", cfg.service.lane), dds::qos::stream());
  dds::Topic t_ref(p, &pivot_msg_GaitReference_desc, lane_topic("GaitReference", cfg.service.lane), dds::qos::stream());
  dds::Topic t_cmd(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Topic t_diag(p, &pivot_msg_MpcDiagnostics_desc, lane_topic("MpcDiagnostics", cfg.service.lane), dds::qos::stream());
  dds::Reader<pivot_msg_RobotState> states(p, t_state, dds::qos::stream_history(16));
  dds::Reader<pivot_msg_GaitReference> refs(p, t_ref, dds::qos::stream_history(16));
  // In the lane's authority partition (the plant ranks by it; the declared strength is only declared).
  dds::Writer<pivot_msg_JointCommand> commands(
      p, t_cmd, dds::qos::command_stream_writer(dds::command_partition(cfg.service.lane), lease, cfg.ownership_strength));
  dds::Writer<pivot_msg_MpcDiagnostics> diags(p, t_diag, dds::qos::stream());
  dds::StatusPublisher status(p, name, cfg.service.status_period_s);
  dds::ServiceCounters counters;
  // Pairs each RobotState with its GaitReference (the cases: pivot/controller/state_reference_join.hpp).
  StateReferenceJoin<RobotStateSample, pivot_msg_GaitReference> join(cfg.reference_timeout_s, cfg.reference_pairing);
  // The answer to each paired sample (its cases: pivot/controller/mpc_responder.hpp).
  MpcResponder responder(model, cc, {name, cfg.damping_gain, cfg.reference_pairing, cfg.impact_anticipation_s});
  std::int64_t inputs_taken_ns = 0;  // when the inputs of the sample being answered were complete

  auto write_command = [&](const JointCommandSample& cmd) {
    pivot_msg_JointCommand msg = dds::to_msg(cmd);
    msg.input_taken_ns = inputs_taken_ns;
    if (!dds::with_injected_fault(msg)) return;  // pivot fault mpc garbage|mute
    commands.write(msg);
    ++counters.messages_out;
  };
  dds::StepStartSilence silence(dds::step_start_silence());
  auto send = [&](const MpcResponse& r) {
    if (r.change == MpcResponse::Change::Recovered) log::info("inputs valid again: torque control");
    if (r.change == MpcResponse::Change::Degraded) log::warn("safe damping command: ", r.damping_reason);
    if (!r.damping_reason.empty()) ++counters.fallbacks, status.set_error(r.damping_reason);
    if (r.input_rejected) ++counters.rejected;
    write_command(r.command);
    if (r.control && r.control->solved) diags.write(dds::to_msg(r.control->mpc, r.command.sensor_seq, dds::wall_ns()));
  };

  // Everything taken, then the newest answerable sample answered: bounded work (one
  // controller update, the QP capped in iterations), never blocks. Runs on each arrival and
  // on the service loop's period (a reference timeout must fire without new data).
  SequenceGaps input_seq;  // RobotState samples never received
  auto on_inputs = [&] {
    while (auto s = states.take()) {
      ++counters.messages_in;
      input_seq.add(s->sensor_seq);
      counters.inputs_lost = input_seq.lost();
      inputs_taken_ns = dds::wall_ns();                                            // answered at once if a repeat or invalid
      if (const JointCommandSample* again = responder.repeat_of(s->sensor_seq)) {  // its command was lost
        write_command(*again);
        continue;
      }
      if (const auto why = dds::robot_state_problem(*s)) {  // no reference will come for it (the planner rejects it too): damping now
        ++counters.rejected;
        send(responder.damping(s->sensor_seq, dds::leg_from_msg(s->stance), "RobotState " + std::to_string(s->sensor_seq) + ": " + *why,
                               dds::wall_ns()));
        join.mark_answered(s->sensor_seq);
        continue;
      }
      if (!join.add_state(s->sensor_seq, dds::from_msg(*s), dds::steady_seconds(), s->step_index)) {
        ++counters.rejected;
        status.set_error("stale RobotState " + std::to_string(s->sensor_seq) + " (a newer sample was answered)");
      }
    }
    while (auto r = refs.take()) {
      ++counters.messages_in;
      join.add_reference(r->sensor_seq, *r, r->step_index);
    }
    inputs_taken_ns = dds::wall_ns();  // the inputs of what next() answers are complete now
    const std::uint64_t superseded_before = join.counters().superseded;
    const auto pair = join.next(dds::steady_seconds());
    counters.rejected += join.counters().superseded - superseded_before;
    if (!pair) return;
    const RobotStateSample& s = pair->state;
    if (silence.silence(s.step_index)) return;  // pivot's fault: late at every impact (fault_switch.hpp)
    std::optional<GaitReferenceSample> ref;
    std::optional<std::string> problem;
    if (pair->reference) problem = dds::gait_reference_problem(*pair->reference), ref = dds::from_msg(*pair->reference, cc.gait);
    const MpcResponse r = responder.respond(s, ref, pair->reference_seq, pair->own_step, problem, dds::wall_ns());
    send(r);
    if (r.control) ++counters.loops;
  };
  dds::InputPump inputs(p, cfg.service.delivery, on_inputs);
  inputs.attach(states);
  inputs.attach(refs);
  dds::enter_realtime(cfg.service.placement);
  log::info("running on domain ", domain, ": RobotState + GaitReference -> JointCommand in partition '",
            dds::command_partition(cfg.service.lane), "' (declared strength ", cfg.ownership_strength, ", liveliness lease ", lease * 1e3,
            " ms, ", input_delivery_name(cfg.service.delivery), " delivery, reference pairing ",
            reference_pairing_name(cfg.reference_pairing), ")");
  const double start = dds::steady_seconds();
  while (!dds::stop_requested() && !(args.max_seconds > 0 && dds::steady_seconds() - start > args.max_seconds)) {
    inputs.pump(std::chrono::milliseconds(5));
    const auto lock = inputs.lock();
    status.tick(responder.degraded() ? pivot_msg_STATE_DEGRADED : (counters.loops ? pivot_msg_STATE_RUNNING : pivot_msg_STATE_READY),
                counters);
    if (inputs.delivery() == InputDelivery::Listener) on_inputs();  // a reference timeout without new data
  }
  const auto lock = inputs.lock();
  status.tick(pivot_msg_STATE_STOPPING, counters, true);
  log::info("stopped after ", counters.loops, " commands (", responder.summary(), ", ", join.counters().superseded,
            " states superseded before their reference arrived, ", join.counters().stale_states, " stale, ", silence.silenced(),
            " left unanswered by fault injection, ", input_seq.lost(), " RobotState samples never received)");
  return 0;
}

}  // namespace pivot::services
