#pragma once
// Per-hop timing of the sensor -> command chain from the stages' own time stamps (wall clock,
// ns, one host): the source time stamp of each sample (when its stage wrote it) and the
// `input_taken_ns` field each stage sets (when it took the input it answers; 0: not stamped). Pure: the
// observer (pivot_monitor) passes the times in. Constant memory: samples older than
// `window` sequence numbers are dropped, percentiles are StreamingQuantiles.
//
// Rows, per sensor sample (docs/performance.md):
//   plant -> estimator    RobotState.taken     - SensorState.sent
//   estimator compute     RobotState.sent      - RobotState.taken
//   estimator -> planner  GaitReference.taken  - RobotState.sent
//   planner compute       GaitReference.sent   - GaitReference.taken
//   MPC inputs complete   JointCommand.taken   - RobotState.sent   (delivery, and the wait for the reference)
//   MPC compute           JointCommand.sent    - JointCommand.taken
//   MPC -> plant          JointCommand.received - JointCommand.sent (the plant's own reception stamp,
//                         GroundTruth.command_receipts)
//   end to end            JointCommand.received - SensorState.sent
//   MPC -> monitor        JointCommand.arrived - JointCommand.sent (arrival at this observer)
//   end to end, monitor   JointCommand.arrived - SensorState.sent
// Only the first command answering a sample counts (a hot standby answers too). The plant's
// receipts and the observer's own copies of the samples may come in either order.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "pivot/latency/quantiles.hpp"

namespace pivot {

class HopTiming {
 public:
  enum Row {
    PlantToEstimator,
    EstimatorCompute,
    EstimatorToPlanner,
    PlannerCompute,
    MpcInputs,
    MpcCompute,
    MpcToPlant,
    EndToEnd,
    MpcToMonitor,
    EndToEndMonitor,
    kRows
  };
  static const char* row_name(Row r) {
    static const char* names[kRows] = {"plant -> estimator",  "estimator compute",  "estimator -> planner", "planner compute",
                                       "MPC inputs complete", "MPC compute",        "MPC -> plant",         "end to end",
                                       "MPC -> monitor",      "end to end, monitor"};
    return names[r];
  }
  static const char* row_key(Row r) {
    static const char* keys[kRows] = {"plant_to_estimator", "estimator_compute", "estimator_to_planner", "planner_compute",
                                      "mpc_inputs",         "mpc_compute",       "mpc_to_plant",         "end_to_end",
                                      "mpc_to_monitor",     "end_to_end_monitor"};
    return keys[r];
  }

  explicit HopTiming(std::uint64_t window = 2000) : window_(window) {}

  void sensor(std::uint64_t seq, std::int64_t sent_ns) {
    Sample& s = at(seq);
    s.sensor_sent = sent_ns;
    s.has_sensor = true;
  }
  void state(std::uint64_t seq, std::int64_t taken_ns, std::int64_t sent_ns) {
    Sample& s = at(seq);
    s.state_taken = taken_ns;
    s.state_sent = sent_ns;
    s.has_state = true;
    if (s.has_sensor && taken_ns) add(PlantToEstimator, taken_ns - s.sensor_sent);
    if (taken_ns) add(EstimatorCompute, sent_ns - taken_ns);
  }
  void reference(std::uint64_t seq, std::int64_t taken_ns, std::int64_t sent_ns) {
    const Sample& s = at(seq);
    if (s.has_state && taken_ns) add(EstimatorToPlanner, taken_ns - s.state_sent);
    if (taken_ns) add(PlannerCompute, sent_ns - taken_ns);
  }
  // End-to-end latencies [us] a call completed: at this observer, and at the plant (when both
  // the command's send stamp and the plant's receipt are in).
  struct EndToEndUs {
    std::optional<double> at_monitor, at_plant;
  };
  // The command answering `seq` as this observer took it; nothing if the sample was answered
  // before (a second writer's command); no end-to-end figure if its sensor sample was not seen.
  EndToEndUs command(std::uint64_t seq, std::int64_t taken_ns, std::int64_t sent_ns, std::int64_t arrived_ns) {
    EndToEndUs out;
    Sample& s = at(seq);
    if (s.answered) return out;
    s.answered = true;
    s.command_sent = sent_ns;
    if (s.has_state && taken_ns) add(MpcInputs, taken_ns - s.state_sent);
    if (taken_ns) add(MpcCompute, sent_ns - taken_ns);
    add(MpcToMonitor, arrived_ns - sent_ns);
    if (s.received) out.at_plant = at_plant(s);
    if (!s.has_sensor) return out;
    add(EndToEndMonitor, arrived_ns - s.sensor_sent);
    out.at_monitor = (arrived_ns - s.sensor_sent) * 1e-3;
    return out;
  }
  // The plant's receipt of the first command answering `seq` (GroundTruth.command_receipts);
  // the end-to-end latency at the plant [us] if that completes the sample.
  std::optional<double> plant_received(std::uint64_t seq, std::int64_t received_ns) {
    Sample& s = at(seq);
    if (s.received) return std::nullopt;
    s.received = received_ns;
    return s.answered ? at_plant(s) : std::nullopt;
  }

  const StreamingQuantiles& row(Row r) const { return rows_[r]; }  // microseconds
  std::size_t samples_held() const { return samples_.size(); }

 private:
  struct Sample {
    std::int64_t sensor_sent = 0, state_taken = 0, state_sent = 0, command_sent = 0, received = 0;
    bool has_sensor = false, has_state = false, answered = false;
  };
  // Both the command's send stamp and the plant's receipt are in.
  std::optional<double> at_plant(const Sample& s) {
    add(MpcToPlant, s.received - s.command_sent);
    if (!s.has_sensor) return std::nullopt;
    add(EndToEnd, s.received - s.sensor_sent);
    return (s.received - s.sensor_sent) * 1e-3;
  }
  Sample& at(std::uint64_t seq) {
    prune(seq);
    return samples_[seq];
  }
  void add(Row r, std::int64_t ns) { rows_[r].add(ns * 1e-3); }
  void prune(std::uint64_t newest) {
    while (!samples_.empty() && samples_.begin()->first + window_ < newest) samples_.erase(samples_.begin());
  }
  std::uint64_t window_;
  std::map<std::uint64_t, Sample> samples_;
  template <std::size_t... I>
  static std::array<StreamingQuantiles, kRows> make_rows(std::index_sequence<I...>) {
    return {((void)I, StreamingQuantiles(0.1, 1e8))...};
  }
  std::array<StreamingQuantiles, kRows> rows_ = make_rows(std::make_index_sequence<kRows>{});
};

}  // namespace pivot
