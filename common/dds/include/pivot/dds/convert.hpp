#pragma once
#include <cstring>
#include <type_traits>
// Message <-> library type translators, one pair per message, used by the writing and the
// reading service alike (never a second copy of a conversion). Round trips are tested in
// tests/dds/convert_test.cpp. Unknown enumerator values survive as CommandMode::Unknown (with the
// raw value) or are reported by the validity checks next to them.
#include <optional>
#include <string>
#include <vector>

#include "GaitReference.h"
#include "GroundTruth.h"
#include "JointCommand.h"
#include "MpcDiagnostics.h"
#include "RobotState.h"
#include "SensorState.h"
#include "EStop.h"
#include "SimControl.h"
#include "pivot/controller/gait_reference.hpp"
#include "pivot/controller/mpc.hpp"
#include "pivot/model/joint_command.hpp"
#include "pivot/model/robot_state.hpp"
#include "pivot/model/sensor_sample.hpp"
#include "pivot/plant/ground_truth.hpp"
#include "pivot/plant/estop_latch.hpp"
#include "pivot/plant/sim_control.hpp"

namespace pivot::dds {

// SensorState <-> SensorSample (+ its sequence number and stamp).
SensorSample from_msg(const pivot_msg_SensorState& m);
pivot_msg_SensorState to_msg(const SensorSample& s, std::uint64_t seq, std::int64_t stamp_ns);

// JointCommand <-> JointCommandSample.
JointCommandSample from_msg(const pivot_msg_JointCommand& m);
pivot_msg_JointCommand to_msg(const JointCommandSample& c);

// RobotState <-> RobotStateSample. An unknown stance value reads as Right: check it with
// robot_state_problem() first.
RobotStateSample from_msg(const pivot_msg_RobotState& m);
pivot_msg_RobotState to_msg(const RobotStateSample& s);
// Why a received RobotState cannot be used (non-finite, unknown stance, marked invalid), or none.
std::optional<std::string> robot_state_problem(const pivot_msg_RobotState& m);

// GaitParameters <-> GaitParameters (the lateral law and its gain are not on the wire: they
// come from `base`).
GaitParameters from_msg(const pivot_msg_GaitParameters& m, GaitParameters base);
pivot_msg_GaitParameters to_msg(const GaitParameters& g);

// GaitReference <-> GaitReferenceSample.
GaitReferenceSample from_msg(const pivot_msg_GaitReference& m, const GaitParameters& base = {});
pivot_msg_GaitReference to_msg(const GaitReferenceSample& r);
// Why a received GaitReference cannot be used (non-finite, time to impact out of [0, 5) s).
std::optional<std::string> gait_reference_problem(const pivot_msg_GaitReference& m);

// GroundTruthSample <-> GroundTruth (written by the plant only; read by monitors and the bridge).
pivot_msg_GroundTruth to_msg(const GroundTruthSample& g);
GroundTruthSample from_msg(const pivot_msg_GroundTruth& m);
// The plant's command receipts in a GroundTruth, the count (from outside) kept inside the array.
std::vector<CommandReceipt> command_receipts(const pivot_msg_GroundTruth& m);

// MpcSolution -> MpcDiagnostics of the solve for `sensor_seq` (written by the MPC only).
pivot_msg_MpcDiagnostics to_msg(const MpcSolution& s, std::uint64_t sensor_seq, std::int64_t stamp_ns);

// EStop <-> EStopSample.
EStopSample from_msg(const pivot_msg_EStop& m);
pivot_msg_EStop to_msg(const EStopSample& s);

// SimControl <-> SimControlSample (unknown commands and clock modes stay visible as such).
SimControlSample from_msg(const pivot_msg_SimControl& m);
pivot_msg_SimControl to_msg(const SimControlSample& c);

// The integer an enum field of a received sample holds. A peer (or a hostile one) can send any
// value; loading it through the C enum type is undefined behaviour in C++ when it is not an
// enumerator (UBSan: "not a valid value for type"), so its bytes are read instead.
template <class E>
int raw_enum(const E& e) {
  static_assert(std::is_enum_v<E>);
  std::underlying_type_t<E> v;
  std::memcpy(&v, &e, sizeof v);
  return static_cast<int>(v);
}
inline Leg leg_from_msg(const pivot_msg_Leg& l) { return raw_enum(l) == pivot_msg_LEG_LEFT ? Leg::Left : Leg::Right; }
inline pivot_msg_Leg leg_to_msg(Leg l) { return l == Leg::Left ? pivot_msg_LEG_LEFT : pivot_msg_LEG_RIGHT; }

}  // namespace pivot::dds
