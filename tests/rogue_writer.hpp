#pragma once
// A rogue controller for the authority tests: a JointCommand writer in `partition`, declaring
// ownership strength `strength`, that answers every sample of `state_topic` it sees with
// 150 N m on every joint.
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "JointCommand.h"
#include "RobotState.h"
#include "pivot/dds/dds.hpp"

namespace pivot::test {

constexpr double kRogueTorque = 150;

struct RogueResult {
  std::uint64_t written = 0, states_seen = 0;
  std::uint32_t matched_readers = 0;  // the most seen at once
};

inline RogueResult run_rogue_writer(const dds::Participant& p, const std::string& state_topic, const std::string& partition,
                                    std::int32_t strength, double seconds) {
  dds::Topic ts(p, &pivot_msg_RobotState_desc, state_topic, dds::qos::stream());
  dds::Topic tc(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Reader<pivot_msg_RobotState> states(p, ts, dds::qos::stream_history(64));
  dds::Qos q = dds::qos::command_stream_writer(partition, 0.02);
  dds_qset_ownership_strength(q.get(), strength);
  dds::Writer<pivot_msg_JointCommand> w(p, tc, q);
  pivot_msg_JointCommand c{};
  c.mode = pivot_msg_MODE_TORQUE;
  for (double& u : c.torque) u = kRogueTorque;
  dds::set_string(c.sender, "rogue");
  RogueResult r;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    states.wait(std::chrono::milliseconds(5));
    while (auto s = states.take()) {
      ++r.states_seen;
      ++c.seq;
      c.sensor_seq = s->sensor_seq;
      w.write(c);
      ++r.written;
    }
    r.matched_readers = std::max(r.matched_readers, w.matched());
  }
  return r;
}

// Whether a GroundTruth tick applied the rogue's torque.
inline bool rogue_applied(const double (&applied)[6]) {
  for (double u : applied)
    if (std::abs(u - kRogueTorque) > 1e-9) return false;
  return true;
}

}  // namespace pivot::test
