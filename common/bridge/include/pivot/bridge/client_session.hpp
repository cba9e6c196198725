#pragma once
// One WebSocket client of pivot bridge: its subscriptions, what it was refused, and its queue
// of samples waiting to be sent. Pure (no sockets): the bridge feeds it frames and samples
// and sends what it hands back.
//
// Behaviour (tests/bridge/bridge_test.cpp, ClientSession.*):
//   * subscribe: to an advertised channel, at most kMaxSubscriptionsPerFrame subscriptions in
//     all; an unknown channel or one too many is refused with a warning status.
//   * unsubscribe: forgets the subscription and its waiting samples.
//   * client publishing (advertise, then binary message frames) only on the topics the bridge
//     was started to allow (--allow-publish), CDR only; anything else refused with a status.
//   * unknown ops, malformed or oversized JSON: refused with an error status; counted.
//   * deliver(): a channel's sample is queued once per subscription to it (a subscription id
//     is the client's own), in the binary message frame.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "pivot/bridge/foxglove_protocol.hpp"
#include "pivot/bridge/latest_per_channel.hpp"

namespace pivot::bridge {

// A sample a client publishes, to be written to DDS as it is (CDR).
struct Publication {
  std::string topic, type_name;
  std::vector<std::uint8_t> cdr;
};

class ClientSession {
 public:
  // publish_topics: the topics clients may publish on (empty: none, the bridge reads only).
  explicit ClientSession(std::size_t queue_capacity = 64, std::set<std::string> publish_topics = {})
      : publish_topics_(std::move(publish_topics)), queue_(queue_capacity) {}

  // The status replies to send for a text frame from the client.
  std::vector<std::string> on_text(const std::string& frame, const std::function<bool(std::uint32_t)>& channel_exists);
  // A binary frame: what to publish, or the status reply refusing it.
  std::variant<Publication, std::string> on_binary(const std::uint8_t* data, std::size_t size);
  void deliver(std::uint32_t channel, std::uint64_t stamp_ns, const std::uint8_t* data, std::size_t size);

  LatestPerChannel& queue() { return queue_; }
  const LatestPerChannel& queue() const { return queue_; }
  std::size_t subscriptions() const { return channel_of_.size(); }
  std::uint64_t refused() const { return refused_; }
  std::uint64_t sent() const { return sent_; }
  std::uint64_t published() const { return published_; }
  void count_sent(std::uint64_t n) { sent_ += n; }

 private:
  std::map<std::uint32_t, std::uint32_t> channel_of_;  // subscription -> channel
  struct ClientChannel {
    std::string topic, type_name;
  };
  std::map<std::uint32_t, ClientChannel> advertised_;  // the client's own channels
  std::set<std::string> publish_topics_;
  LatestPerChannel queue_;
  std::uint64_t refused_ = 0, sent_ = 0, published_ = 0;
};

}  // namespace pivot::bridge
