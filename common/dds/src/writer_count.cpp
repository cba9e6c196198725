#include "pivot/dds/writer_count.hpp"

namespace pivot::dds {

std::uint32_t matched_writer_count(dds_entity_t reader) {
  const dds_return_t n = dds_get_matched_publications(reader, nullptr, 0);
  return n > 0 ? static_cast<std::uint32_t>(n) : 0;
}

bool WriterCount::check(dds_entity_t reader) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < period_) return false;
  last_ = now;
  const std::uint32_t n = matched_writer_count(reader);
  const bool changed = n != writers_;
  writers_ = n;
  return changed;
}

}  // namespace pivot::dds
