#pragma once
// Percentiles of a stream in constant memory: a histogram with logarithmic bins (a fixed
// relative resolution) between `lo` and `hi`; values outside are counted in the first/last
// bin and min/max are kept exactly. A run of any length costs the same few kilobytes (the
// monitor held every tick of a 40-minute walk before: 27 MB).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pivot {

class StreamingQuantiles {
 public:
  // Bins of relative width `resolution` (0.01: a percentile is within 1 % of the exact one).
  StreamingQuantiles(double lo, double hi, double resolution = 0.01)
      : lo_(lo),
        log_step_(std::log1p(resolution)),
        bins_(static_cast<std::size_t>(std::ceil(std::log(hi / lo) / std::log1p(resolution))) + 1, 0) {}

  void add(double v) {
    if (!std::isfinite(v)) return;
    if (n_ == 0) min_ = max_ = v;
    min_ = std::min(min_, v);
    max_ = std::max(max_, v);
    ++n_;
    ++bins_[bin(v)];
  }

  // p in [0, 100]; 0 for no values. Exact at 0 and 100; else the bin's geometric middle,
  // clamped to [min, max].
  double percentile(double p) const {
    if (n_ == 0) return 0;
    if (p <= 0) return min_;
    if (p >= 100) return max_;
    const std::uint64_t rank = static_cast<std::uint64_t>(p / 100 * (n_ - 1) + 0.5);  // as the nearest-rank of a sorted vector
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      seen += bins_[i];
      if (seen > rank) return std::clamp(lo_ * std::exp((i + 0.5) * log_step_), min_, max_);
    }
    return max_;
  }
  std::uint64_t count() const { return n_; }
  // Every non-empty bin as f(lower edge, upper edge, count), in increasing order (histograms).
  template <class F>
  void for_each_bin(F f) const {
    for (std::size_t i = 0; i < bins_.size(); ++i)
      if (bins_[i]) f(lo_ * std::exp(i * log_step_), lo_ * std::exp((i + 1) * log_step_), bins_[i]);
  }
  void clear() {
    std::fill(bins_.begin(), bins_.end(), 0);
    n_ = 0;
  }

 private:
  std::size_t bin(double v) const {
    if (v <= lo_) return 0;
    const double i = std::log(v / lo_) / log_step_;
    return std::min(bins_.size() - 1, static_cast<std::size_t>(i));
  }
  double lo_, log_step_;
  std::vector<std::uint64_t> bins_;
  std::uint64_t n_ = 0;
  double min_ = 0, max_ = 0;
};

}  // namespace pivot
