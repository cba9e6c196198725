#pragma once
// What the bridge holds for one client: per subscription, at most `capacity` samples not yet
// sent. A client that keeps up gets every sample; one that reads slower than the stack
// publishes loses the oldest pending ones (counted), so what it gets is the newest, and it is
// never queued without bound: the memory a client costs is capped by its subscriptions, and
// the DDS side never waits for it. Pure.
//
// Behaviour (tests/bridge/bridge_test.cpp):
//   * put() appends; beyond `capacity` pending for that subscription the oldest is dropped.
//   * take_all() hands out every pending sample in the order they were put, and empties.
//   * forget() drops a subscription's pending samples (unsubscribe), not counted as dropped.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <vector>

namespace pivot::bridge {

class LatestPerChannel {
 public:
  struct Pending {
    std::uint32_t subscription;
    std::uint64_t order;
    std::vector<std::uint8_t> frame;
  };
  explicit LatestPerChannel(std::size_t capacity = 64) : capacity_(std::max<std::size_t>(capacity, 1)) {}

  void put(std::uint32_t subscription, std::vector<std::uint8_t> frame) {
    auto& q = pending_[subscription];
    if (q.size() >= capacity_) {
      bytes_ -= q.front().frame.size();
      q.pop_front();
      ++dropped_;
    }
    bytes_ += frame.size();
    q.push_back({subscription, next_++, std::move(frame)});
  }
  std::vector<Pending> take_all() {
    std::vector<Pending> out;
    for (auto& [s, q] : pending_)
      for (auto& p : q) out.push_back(std::move(p));
    pending_.clear();
    bytes_ = 0;
    std::sort(out.begin(), out.end(), [](const Pending& a, const Pending& b) { return a.order < b.order; });
    return out;
  }
  void forget(std::uint32_t subscription) {
    if (auto it = pending_.find(subscription); it != pending_.end()) {
      for (const auto& p : it->second) bytes_ -= p.frame.size();
      pending_.erase(it);
    }
  }
  std::size_t pending() const {
    std::size_t n = 0;
    for (const auto& [s, q] : pending_) n += q.size();
    return n;
  }
  std::size_t pending_bytes() const { return bytes_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::size_t capacity_;
  std::map<std::uint32_t, std::deque<Pending>> pending_;
  std::uint64_t next_ = 0, dropped_ = 0;
  std::size_t bytes_ = 0;
};

}  // namespace pivot::bridge
