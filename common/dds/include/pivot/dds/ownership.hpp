#pragma once
// Who writes a topic: the live writers matched by a reader with their ownership strengths
// (the plant reports a second writer of equal strength as a conflict), and the strengths of
// the writers already on a topic as seen through discovery (a starting MPC that finds a
// live command writer makes itself the standby, below it).
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pivot/dds/dds.hpp"

namespace pivot::dds {

struct WriterInfo {
  std::int32_t strength = 0;
  bool exclusive = false;
  dds_instance_handle_t handle = 0;
};

// Writers currently matched by `reader`.
std::vector<WriterInfo> matched_writers(dds_entity_t reader);
// Ownership strengths of the writers of `topic` that discovery shows within `wait` (own
// participant's writers included).
std::vector<std::int32_t> writer_strengths(const Participant& p, const std::string& topic, std::chrono::milliseconds wait);
// Two or more matched writers share the highest strength: ownership between them is decided
// by GUID order alone, which is never what an operator meant.
bool ambiguous_owner(const std::vector<WriterInfo>& writers);

// The ownership strength each writer of a reader declared (from discovery), by publication
// handle, looked up once per writer.
class WriterStrengths {
 public:
  std::int32_t of(dds_entity_t reader, dds_instance_handle_t writer);

 private:
  std::map<dds_instance_handle_t, std::int32_t> known_;
};

// Watches the writers a reader matches, at most every `period`: how many, and whether two of
// them share the highest strength (a second controller on the command topic?).
class WriterConflictWatch {
 public:
  explicit WriterConflictWatch(std::chrono::milliseconds period = std::chrono::milliseconds(100)) : period_(period) {}
  enum class Change { None, Began, Ended };
  Change check(dds_entity_t reader);
  bool conflict() const { return conflict_; }
  std::uint32_t writers() const { return writers_; }

 private:
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point last_{};
  bool conflict_ = false;
  std::uint32_t writers_ = 0;
};

}  // namespace pivot::dds
