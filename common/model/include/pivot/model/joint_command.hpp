#pragma once
// A torque command to the plant as the library sees it (the IDL JointCommand without DDS;
// converted by pivot/dds/convert.hpp). Joint order as in the sensors (physical joints).
#include <cstdint>
#include <optional>
#include <string>

#include "pivot/model/joint_map.hpp"

namespace pivot {

enum class CommandMode { Torque, Damping, Zero, Unknown };

struct JointCommandSample {
  std::uint64_t seq = 0;         // the sender's own counter
  std::uint64_t sensor_seq = 0;  // the sensor sample it answers
  std::int64_t stamp_ns = 0;     // the sender's clock when computed
  CommandMode mode = CommandMode::Zero;
  int raw_mode = 0;                          // the mode as received (shown when it is Unknown)
  JointVector torque = JointVector::Zero();  // [N m], Torque mode
  double damping_gain = 0;                   // [N m s/rad], Damping mode; <= 0: the plant's default
  std::string sender;
  // The torque anticipated for the first sample after an impact the sender predicts (its
  // answer to the predicted post-impact state, [PA eq. 4]): what the plant applies at that
  // impact until the answer to the impact's own sample arrives. Empty: no impact predicted.
  std::optional<JointVector> impact_torque;
  // From the transport, not the message: who wrote it (a DDS publication handle) and its rank,
  // the authority of the partition it writes in (pivot/dds/authority.hpp), never declared by it.
  std::uint64_t writer = 0;
  std::int32_t writer_rank = 0;
  std::int64_t received_ns = 0;  // the receiver's wall clock when it arrived (0: not stamped)
};

}  // namespace pivot
