#pragma once
// What the simulation knows and a real robot does not (the IDL GroundTruth without DDS;
// converted by pivot/dds/convert.hpp): exact state, bodies, COM, angular momentum ([PA eq. 1])
// and contact force of a plant, for monitors, tests and plots.
#include <cstdint>
#include <string>
#include <vector>

#include "pivot/plant/plant.hpp"

namespace pivot {

// A command as the plant received it: the sample it answers and the wall clock at reception.
struct CommandReceipt {
  std::uint64_t sensor_seq = 0;
  std::int64_t received_ns = 0;
};

struct GroundTruthSample {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  double sim_time = 0;
  Leg stance = Leg::Right;
  std::uint32_t step_index = 0;
  CanonicalState state;
  RobotBodies bodies;
  StanceFrame frame;
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_velocity = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d com_stance = Eigen::Vector3d::Zero(), com_velocity_stance = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  // about the pivot, stance frame
  Eigen::Vector3d pivot_force = Eigen::Vector3d::Zero();       // stance frame
  JointVector applied_torque = JointVector::Zero();
  std::uint64_t clamped_commands = 0, rejected_commands = 0;
  bool fallen = false;
  std::string fall_reason;
  // Commands inside the tick (pivot::PlantStage): receipts since the previous sample (at most
  // kMaxCommandReceipts; the rest counted as dropped), and ticks stepped with a late command.
  static constexpr std::size_t kMaxCommandReceipts = 4;
  std::vector<CommandReceipt> command_receipts;
  std::uint64_t command_receipts_dropped = 0;
  std::uint64_t late_command_ticks = 0;
  std::uint64_t backup_ticks = 0;  // real time: ticks served by the backup thread (the primary core was late)
  // Redundant lanes (pivot::CommandArbiter), since start.
  std::string command_source;  // the owner's sender name
  std::uint64_t source_switches = 0;
  double max_switch_jump = 0;       // [N m]
  double max_lane_divergence = 0;   // [N m]
  bool estopped = false;            // the e-stop is engaged (EStop)
  std::uint64_t damping_ticks = 0;  // watchdog, stance-switch and the owner's own damping/zero-command ticks
  std::array<FootContact, 2> feet;  // [0] right, [1] left (world)
  std::string contact_model;        // "pinned" | "frictional"
};

// The plant's ground truth now; `seq` is the sensor sample published with it.
GroundTruthSample ground_truth(const Plant& plant, std::uint64_t seq, std::uint64_t rejected_commands);

}  // namespace pivot
