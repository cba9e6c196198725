#include "pivot/bridge/client_session.hpp"

#include <variant>

namespace pivot::bridge {

std::vector<std::string> ClientSession::on_text(const std::string& frame, const std::function<bool(std::uint32_t)>& channel_exists) {
  std::vector<std::string> replies;
  const ClientMessage m = parse_client_text(frame);
  if (const auto* s = std::get_if<Subscribe>(&m)) {
    for (const auto& e : s->subscriptions) {
      if (!channel_exists(e.channel_id)) {
        ++refused_;
        replies.push_back(status_json(1, "no channel " + std::to_string(e.channel_id)));
      } else if (channel_of_.size() >= kMaxSubscriptionsPerFrame && !channel_of_.count(e.id)) {
        ++refused_;
        replies.push_back(status_json(1, "more than " + std::to_string(kMaxSubscriptionsPerFrame) + " subscriptions"));
      } else {
        channel_of_[e.id] = e.channel_id;
      }
    }
  } else if (const auto* u = std::get_if<Unsubscribe>(&m)) {
    for (const std::uint32_t id : u->subscription_ids) {
      channel_of_.erase(id);
      queue_.forget(id);
    }
  } else {
    ++refused_;
    replies.push_back(status_json(2, std::get<Refused>(m).reason));
  }
  return replies;
}

std::vector<std::string> ClientSession::on_binary() {
  ++refused_;
  return {status_json(2, "binary client messages (client publishing) are not enabled: the bridge reads only")};
}

void ClientSession::deliver(std::uint32_t channel, std::uint64_t stamp_ns, const std::uint8_t* data, std::size_t size) {
  for (const auto& [sub, ch] : channel_of_)
    if (ch == channel) queue_.put(sub, message_data_frame(sub, stamp_ns, data, size));
}

}  // namespace pivot::bridge
