#pragma once
// One WebSocket client of pivot bridge: its subscriptions, what it was refused, and its queue
// of samples waiting to be sent. Pure (no sockets): the bridge feeds it frames and samples
// and sends what it hands back.
//
// Behaviour (tests/bridge_test.cpp, ClientSession.*):
//   * subscribe: to an advertised channel, at most kMaxSubscriptionsPerFrame subscriptions in
//     all; an unknown channel or one too many is refused with a warning status.
//   * unsubscribe: forgets the subscription and its waiting samples.
//   * anything else (publishing, unknown ops, malformed or oversized JSON, binary frames):
//     refused with an error status; counted.
//   * deliver(): a channel's sample is queued once per subscription to it (a subscription id
//     is the client's own), in the binary message frame.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pivot/bridge/foxglove_protocol.hpp"
#include "pivot/bridge/latest_per_channel.hpp"

namespace pivot::bridge {

class ClientSession {
 public:
  explicit ClientSession(std::size_t queue_capacity = 64) : queue_(queue_capacity) {}

  // The status replies to send for a text frame from the client.
  std::vector<std::string> on_text(const std::string& frame, const std::function<bool(std::uint32_t)>& channel_exists);
  std::vector<std::string> on_binary();
  void deliver(std::uint32_t channel, std::uint64_t stamp_ns, const std::uint8_t* data, std::size_t size);

  LatestPerChannel& queue() { return queue_; }
  const LatestPerChannel& queue() const { return queue_; }
  std::size_t subscriptions() const { return channel_of_.size(); }
  std::uint64_t refused() const { return refused_; }
  std::uint64_t sent() const { return sent_; }
  void count_sent(std::uint64_t n) { sent_ += n; }

 private:
  std::map<std::uint32_t, std::uint32_t> channel_of_;  // subscription -> channel
  LatestPerChannel queue_;
  std::uint64_t refused_ = 0, sent_ = 0;
};

}  // namespace pivot::bridge
