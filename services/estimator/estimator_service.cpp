// The estimator service: SensorState -> RobotState (the paper's state from sensors only).
#include "estimator_component.hpp"

#include <chrono>
#include <limits>

#include "RobotState.h"
#include "SensorState.h"
#include "pivot/config/service_section.hpp"
#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/fault_switch.hpp"
#include "pivot/dds/delay_line.hpp"
#include "pivot/dds/input_pump.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/estimator/estimator_config.hpp"
#include "pivot/log.hpp"
#include "pivot/stream/answer_cache.hpp"
#include "pivot/stream/sequence_gaps.hpp"

using namespace pivot;

namespace pivot::services {

const dds::ServiceSpec& estimator_spec() {
  static const dds::ServiceSpec spec{"estimator", "estimator.yaml", "SensorState -> RobotState: the paper's state from sensors only.", {}};
  return spec;
}

int run_estimator(const dds::ServiceArgs& args) {
  const YamlReader cfg = YamlReader::from_file(args.config);
  cfg.only_keys({"service", "robot", "estimator", "fault_injection"});
  const EstimatorConfig ec = cfg.has("estimator") ? load_estimator_config(cfg.child("estimator")) : EstimatorConfig{};
  const ServiceSection service = load_service_section(cfg, "estimator");
  const int domain = dds::domain_from_env(args.domain.value_or(service.domain));
  const BipedModel model(load_robot_parameters(resolve_config(cfg.text("robot", "robot.yaml"))));
  dds::place_service(service.placement, FifoAt::Later);  // SCHED_FIFO once started: enter_realtime below
  dds::Participant p(domain);
  // A standby lane's estimator reads its own copy of the sensor stream (SensorState_b, written by
  // the plant after lane a's, from another core where it has one), so lane b's reader costs
  // lane a's sample nothing on the plant's tick.
  dds::Topic t_sensor(p, &pivot_msg_SensorState_desc, lane_topic("SensorState", service.lane), dds::qos::stream());
  dds::Topic t_state(p, &pivot_msg_RobotState_desc, lane_topic("RobotState", service.lane), dds::qos::stream());
  dds::Reader<pivot_msg_SensorState> sensors(p, t_sensor, dds::qos::stream_history(16));
  dds::Writer<pivot_msg_RobotState> writer(p, t_state, dds::qos::stream());
  // Off unless the config asks for it: tests delay a fraction of the RobotState samples.
  const dds::DelayInjection delay =
      cfg.has("fault_injection") ? dds::load_delay_injection(cfg.child("fault_injection")) : dds::DelayInjection{};
  dds::DelayLine<pivot_msg_RobotState> states(writer, delay);
  if (delay.active())
    log::warn("fault injection: ", delay.fraction * 100, " % of the RobotState samples delayed by ", delay.delay_s * 1e3, " ms");
  dds::StatusPublisher status(p, service.name, service.status_period_s);
  dds::ServiceCounters counters;
  std::optional<StateEstimator> est;
  AnswerCache<RobotStateSample> answers;  // a lockstep re-publication gets the same answer again
  auto write = [&](const RobotStateSample& r, std::int64_t taken_ns) {
    pivot_msg_RobotState msg = dds::to_msg(r);
    msg.input_taken_ns = taken_ns;
    if (!dds::with_injected_fault(msg)) return;  // pivot fault estimator garbage|mute
    states.write(msg);
    ++counters.messages_out;
  };
  // Every SensorState taken: bounded work (one estimate each), never blocks.
  SequenceGaps input_seq;  // SensorState samples never received
  auto on_sensors = [&] {
    while (auto m = sensors.take()) {
      const std::int64_t taken_ns = dds::wall_ns();
      ++counters.messages_in;
      input_seq.add(m->seq);
      counters.inputs_lost = input_seq.lost();
      const auto seen = answers.classify(m->seq);
      if (seen == AnswerCache<RobotStateSample>::Kind::Old) continue;  // out of order
      if (seen == AnswerCache<RobotStateSample>::Kind::Repeat) {       // re-published (lockstep): an answer was lost
        answers.count_repeat();
        write(answers.last(), taken_ns);
        continue;
      }
      const SensorSample s = dds::from_msg(*m);
      if (!est) {  // the initial stance from the contacts
        if (s.foot_contact[0] == s.foot_contact[1]) {
          ++counters.rejected;
          status.set_error("cannot tell the stance leg: both or no foot in contact");
          if (counters.rejected == 1)
            log::warn("SensorState ", m->seq,
                      " rejected: cannot tell the stance leg: both or no foot in contact (counted in ServiceStatus)");
          continue;
        }
        est.emplace(model, ec, s.foot_contact[0] ? Leg::Right : Leg::Left);
        log::info("initial stance: ", leg_name(s.foot_contact[0] ? Leg::Right : Leg::Left));
      }
      const Estimate e = est->update(s);
      if (!e.valid) {
        ++counters.rejected;
        status.set_error("SensorState " + std::to_string(m->seq) + " rejected: " + e.reason);
        log::warn("SensorState ", m->seq, " rejected: ", e.reason);
      }
      if (e.stance_switched) log::info("step ", e.step_index, ": stance ", leg_name(e.stance));
      answers.remember(m->seq, robot_state(e, m->seq, m->stamp_ns));
      write(answers.last(), taken_ns);
      ++counters.loops;
    }
  };
  dds::InputPump inputs(p, service.delivery, on_sensors);
  inputs.attach(sensors);
  dds::enter_realtime(service.placement);
  log::info("running on domain ", domain, ": SensorState -> RobotState (", input_delivery_name(service.delivery), " delivery)");
  const auto start = std::chrono::steady_clock::now();
  while (!dds::stop_requested()) {
    if (args.max_seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(args.max_seconds)) break;
    bool held = false;
    {
      const auto lock = inputs.lock();
      status.tick(est ? pivot_msg_STATE_RUNNING : pivot_msg_STATE_READY, counters);
      states.flush();
      held = states.pending();
    }
    inputs.pump(held ? std::chrono::milliseconds(1) : std::chrono::milliseconds(50));
  }
  const auto lock = inputs.lock();
  status.tick(pivot_msg_STATE_STOPPING, counters, true);
  const std::string rejected = counters.rejected ? ", " + std::to_string(counters.rejected) + " SensorState samples rejected" : "";
  log::info("stopped after ", counters.loops, " estimates (", answers.repeats(), " re-published samples answered again, ", input_seq.lost(),
            " SensorState samples never received", rejected, ")");
  return 0;
}

}  // namespace pivot::services
