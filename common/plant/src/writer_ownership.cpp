#include "pivot/plant/writer_ownership.hpp"

#include <stdexcept>

namespace pivot {

void OwnershipConfig::validate() const {
  if (min_strength > max_strength) throw std::invalid_argument("min ownership strength must be <= the max");
  if (!(lease_s > 0)) throw std::invalid_argument("owner lease must be > 0");
}

WriterOwnership::WriterOwnership(const OwnershipConfig& config) : config_(config) { config_.validate(); }

WriterOwnership::Role WriterOwnership::offer(std::uint64_t writer, std::int32_t strength, double now) {
  if (strength < config_.min_strength || strength > config_.max_strength) return Role::OutOfRange;
  writers_[writer] = {strength, now};
  owner_ = owner(now);
  return owner_ == writer ? Role::Owner : Role::Standby;
}

std::optional<std::uint64_t> WriterOwnership::owner(double now) const {
  std::optional<std::uint64_t> best;
  std::int32_t best_strength = 0;
  for (const auto& [id, s] : writers_) {
    if (!live(s, now)) continue;
    const bool stronger = !best || s.strength > best_strength;
    const bool tie_kept = best && s.strength == best_strength && owner_ == id;  // the current owner keeps a tie
    if (stronger || tie_kept) {
      best = id;
      best_strength = s.strength;
    }
  }
  return best;
}

int WriterOwnership::live_writers(double now) const {
  int n = 0;
  for (const auto& [id, s] : writers_) n += live(s, now);
  return n;
}

}  // namespace pivot
