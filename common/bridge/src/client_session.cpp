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
  } else if (const auto* a = std::get_if<ClientAdvertise>(&m)) {
    for (const auto& c : a->channels) {
      std::string why;
      if (publish_topics_.empty())
        why = "the bridge reads only: client publishing is not enabled (pivot bridge --allow-publish TOPICS)";
      else if (!publish_topics_.count(c.topic))
        why = "publishing on " + c.topic + " is not allowed";
      else if (c.encoding != "cdr")
        why = "encoding " + c.encoding + ": only cdr";
      else if (c.schema_name.empty())
        why = "a channel needs its schemaName (the DDS type name)";
      else if (advertised_.size() >= kMaxSubscriptionsPerFrame && !advertised_.count(c.id))
        why = "too many channels";
      if (!why.empty()) {
        ++refused_;
        replies.push_back(status_json(2, why));
        continue;
      }
      advertised_[c.id] = {c.topic, c.schema_name};
    }
  } else if (const auto* u = std::get_if<ClientUnadvertise>(&m)) {
    for (const std::uint32_t id : u->channel_ids) advertised_.erase(id);
  } else {
    ++refused_;
    replies.push_back(status_json(2, std::get<Refused>(m).reason));
  }
  return replies;
}

std::variant<Publication, std::string> ClientSession::on_binary(const std::uint8_t* data, std::size_t size) {
  const auto d = parse_client_binary(data, size);
  std::string why;
  if (const auto* r = std::get_if<Refused>(&d))
    why = r->reason;
  else if (publish_topics_.empty())
    why = "binary client messages (client publishing) are not enabled: the bridge reads only";
  else if (!advertised_.count(std::get<ClientData>(d).channel_id))
    why = "no advertised client channel " + std::to_string(std::get<ClientData>(d).channel_id);
  else if (std::get<ClientData>(d).payload.size() < 4)
    why = "a CDR payload starts with its 4-byte encapsulation header";
  if (!why.empty()) {
    ++refused_;
    return status_json(2, why);
  }
  const ClientData& c = std::get<ClientData>(d);
  const ClientChannel& ch = advertised_.at(c.channel_id);
  ++published_;
  return Publication{ch.topic, ch.type_name, c.payload};
}

void ClientSession::deliver(std::uint32_t channel, std::uint64_t stamp_ns, const std::uint8_t* data, std::size_t size) {
  for (const auto& [sub, ch] : channel_of_)
    if (ch == channel) queue_.put(sub, message_data_frame(sub, stamp_ns, data, size));
}

}  // namespace pivot::bridge
