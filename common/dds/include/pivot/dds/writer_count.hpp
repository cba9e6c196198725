#pragma once
// How many writers a reader matches (the plant counts its JointCommand writers; which one drives
// is pivot::SourceArbitration's decision, from what each answers and the partition it writes
// in, pivot/dds/authority.hpp).
#include <chrono>
#include <cstdint>

#include "pivot/dds/dds.hpp"

namespace pivot::dds {

// Writers currently matched by `reader`.
std::uint32_t matched_writer_count(dds_entity_t reader);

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
