#pragma once
// Who writes a topic: the live writers matched by a reader with their ownership strengths
// (the plant counts its JointCommand writers; which one drives is pivot::SourceArbitration's
// decision, from what each answers).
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

// The ownership strength each writer of a reader declared (from discovery), by publication
// handle, looked up once per writer.
class WriterStrengths {
 public:
  std::int32_t of(dds_entity_t reader, dds_instance_handle_t writer);

 private:
  std::map<dds_instance_handle_t, std::int32_t> known_;
};

// Counts the writers a reader matches, at most every `period`; true when the count changed.
class WriterCount {
 public:
  explicit WriterCount(std::chrono::milliseconds period = std::chrono::milliseconds(100)) : period_(period) {}
  bool check(dds_entity_t reader);
  std::uint32_t writers() const { return writers_; }

 private:
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point last_{};
  std::uint32_t writers_ = 0;
};

}  // namespace pivot::dds
