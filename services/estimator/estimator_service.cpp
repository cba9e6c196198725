// The estimator service: SensorState -> RobotState (the paper's state from sensors only).
#include <chrono>

#include "RobotState.h"
#include "SensorState.h"
#include "pivot/config/load.hpp"
#include "pivot/dds/delay_line.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/estimator/state_estimator.hpp"
#include "pivot/log.hpp"

using namespace pivot;

namespace {

EstimatorConfig load_estimator(const YamlReader& r) {
  r.only_keys({"service", "robot", "estimator", "fault_injection"});
  EstimatorConfig c;
  if (r.has("estimator")) {
    const YamlReader e = r.child("estimator");
    e.only_keys({"contact_force_on", "velocity_cutoff_hz", "sample_rate_hz", "encoder_resolution", "encoder_velocity_std",
                 "imu_angle_std", "gyro_std"});
    c.contact_force_on = e.number("contact_force_on", c.contact_force_on);
    c.velocity_cutoff_hz = e.number("velocity_cutoff_hz", c.velocity_cutoff_hz);
    c.sample_rate_hz = e.number("sample_rate_hz", c.sample_rate_hz);
    c.encoder_resolution = e.number("encoder_resolution", c.encoder_resolution);
    c.encoder_velocity_std = e.number("encoder_velocity_std", c.encoder_velocity_std);
    c.imu_angle_std = e.number("imu_angle_std", c.imu_angle_std);
    c.gyro_std = e.number("gyro_std", c.gyro_std);
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.origin() + ": " + e.what());
  }
  return c;
}

// Off unless the config asks for it: tests delay a fraction of the RobotState samples.
dds::DelayInjection load_fault_injection(const YamlReader& r) {
  dds::DelayInjection d;
  if (!r.has("fault_injection")) return d;
  const YamlReader f = r.child("fault_injection");
  f.only_keys({"delay_fraction", "delay_s", "seed"});
  d.fraction = f.number("delay_fraction", 0.0);
  d.delay_s = f.number("delay_s", 0.0);
  d.seed = static_cast<unsigned>(f.number("seed", 1));
  if (!(d.fraction >= 0 && d.fraction <= 1)) f.fail("delay_fraction", "must be in [0, 1]");
  if (!(d.delay_s >= 0 && d.delay_s <= 1)) f.fail("delay_s", "must be in [0, 1] s");
  return d;
}

SensorSample to_sample(const pivot_msg_SensorState& m) {
  SensorSample s;
  for (int i = 0; i < 6; ++i) {
    s.joint_position(i) = m.joint_position[i];
    s.joint_velocity(i) = m.joint_velocity[i];
    s.joint_torque(i) = m.joint_torque[i];
  }
  s.imu_orientation = Eigen::Quaterniond(m.imu_orientation.w, m.imu_orientation.x, m.imu_orientation.y, m.imu_orientation.z);
  s.imu_angular_velocity = {m.imu_angular_velocity.x, m.imu_angular_velocity.y, m.imu_angular_velocity.z};
  s.imu_linear_acceleration = {m.imu_linear_acceleration.x, m.imu_linear_acceleration.y, m.imu_linear_acceleration.z};
  for (int k = 0; k < 2; ++k) {
    s.foot_contact[k] = m.foot_contact[k];
    s.foot_normal_force[k] = m.foot_normal_force[k];
  }
  return s;
}

void put(pivot_msg_Vector3& v, const Eigen::Vector3d& e) { v = {e.x(), e.y(), e.z()}; }

}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "estimator";
  const dds::ServiceArgs args = dds::parse_service_args(argc, argv, "pivot_estimator", resolve_config("estimator.yaml"));
  dds::install_stop_handlers();
  try {
    const YamlReader cfg = YamlReader::from_file(resolve_config(args.config));
    const EstimatorConfig ec = load_estimator(cfg);
    const ServiceSection service = load_service_section(cfg, "estimator");
    int domain = service.domain;
    const double status_period = service.status_period_s;
    domain = dds::domain_from_env(args.domain.value_or(domain));
    const BipedModel model(load_robot_parameters(resolve_config(cfg.text("robot", "robot.yaml"))));
    dds::Participant p(domain);
    dds::Topic t_sensor(p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
    dds::Topic t_state(p, &pivot_msg_RobotState_desc, "RobotState", dds::qos::stream());
    dds::Reader<pivot_msg_SensorState> sensors(p, t_sensor, dds::qos::stream_history(16));
    dds::Writer<pivot_msg_RobotState> writer(p, t_state, dds::qos::stream());
    const dds::DelayInjection delay = load_fault_injection(cfg);
    dds::DelayLine<pivot_msg_RobotState> states(writer, delay);
    if (delay.active())
      log::warn("fault injection: ", delay.fraction * 100, " % of the RobotState samples delayed by ", delay.delay_s * 1e3, " ms");
    dds::StatusPublisher status(p, "estimator", status_period);
    dds::ServiceCounters counters;
    std::optional<StateEstimator> est;
    std::uint64_t last_seq = 0;
    bool have_seq = false;
    log::info("running on domain ", domain, ": SensorState -> RobotState");
    const auto start = std::chrono::steady_clock::now();
    while (!dds::stop_requested()) {
      if (args.max_seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(args.max_seconds)) break;
      status.tick(est ? pivot_msg_STATE_RUNNING : pivot_msg_STATE_READY, counters);
      const bool got = sensors.wait(states.pending() ? std::chrono::milliseconds(1) : std::chrono::milliseconds(50));
      states.flush();
      if (!got) continue;
      while (auto m = sensors.take()) {
        ++counters.messages_in;
        if (have_seq && m->seq <= last_seq) continue;  // a re-publication (lockstep) or out of order
        const SensorSample s = to_sample(*m);
        if (!est) {  // the initial stance from the contacts
          if (s.foot_contact[0] == s.foot_contact[1]) {
            ++counters.rejected;
            status.set_error("cannot tell the stance leg: both or no foot in contact");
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
        pivot_msg_RobotState r{};
        r.sensor_seq = m->seq;
        r.stamp_ns = m->stamp_ns;
        r.stance = e.stance == Leg::Right ? pivot_msg_LEG_RIGHT : pivot_msg_LEG_LEFT;
        r.step_index = e.step_index;
        for (int i = 0; i < kNumQ; ++i) {
          r.q[i] = e.state.q(i);
          r.qd[i] = e.state.qd(i);
          r.q_std[i] = e.q_std(i);
          r.qd_std[i] = e.qd_std(i);
        }
        put(r.com_stance, e.com);
        put(r.com_velocity_stance, e.com_vel);
        put(r.angular_momentum, e.L);
        r.valid = e.valid;
        states.write(r);
        ++counters.messages_out;
        ++counters.loops;
        last_seq = m->seq;
        have_seq = true;
      }
    }
    status.tick(pivot_msg_STATE_STOPPING, counters, true);
    log::info("stopped after ", counters.loops, " estimates");
    return 0;
  } catch (const ConfigError& e) {
    log::error("configuration error: ", e.what());
    return 3;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return 1;
  }
}
