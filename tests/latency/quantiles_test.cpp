// Streaming percentiles (pivot/latency/quantiles.hpp) against exact ones on sorted data.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pivot/latency/quantiles.hpp"

using pivot::StreamingQuantiles;

namespace {
double exact(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p / 100 * (v.size() - 1) + 0.5))];
}
}  // namespace

TEST(StreamingQuantiles, WithinTheResolutionOfTheExactPercentiles) {
  std::mt19937 rng(1);
  std::lognormal_distribution<double> latency(std::log(400.0), 0.6);  // microseconds, a long tail
  StreamingQuantiles q(1.0, 1e7, 0.01);
  std::vector<double> all;
  for (int i = 0; i < 200000; ++i) {
    const double v = latency(rng);
    q.add(v);
    all.push_back(v);
  }
  for (const double p : {1.0, 10.0, 50.0, 90.0, 99.0, 99.9}) EXPECT_NEAR(q.percentile(p), exact(all, p), 0.01 * exact(all, p)) << "p" << p;
  EXPECT_EQ(q.percentile(0), *std::min_element(all.begin(), all.end()));
  EXPECT_EQ(q.percentile(100), *std::max_element(all.begin(), all.end()));
  EXPECT_EQ(q.count(), all.size());
}

TEST(StreamingQuantiles, OutOfRangeAndEmpty) {
  StreamingQuantiles q(1.0, 100.0);
  EXPECT_EQ(q.percentile(50), 0);
  q.add(0.01);          // below lo: first bin, min exact
  q.add(1e6);           // above hi: last bin, max exact
  q.add(std::nan(""));  // ignored
  EXPECT_EQ(q.count(), 2u);
  EXPECT_EQ(q.percentile(0), 0.01);
  EXPECT_EQ(q.percentile(100), 1e6);
  q.clear();
  EXPECT_EQ(q.count(), 0u);
}
