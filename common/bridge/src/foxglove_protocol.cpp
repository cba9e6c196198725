#include "pivot/bridge/foxglove_protocol.hpp"

#include <nlohmann/json.hpp>

namespace pivot::bridge {

using nlohmann::json;

std::string server_info_json(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"}, {"name", name}, {"capabilities", json::array()}, {"supportedEncodings", json::array()},
              {"metadata", json::object()}, {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels)
    list.push_back({{"id", c.id}, {"topic", c.topic}, {"encoding", c.encoding}, {"schemaName", c.schema_name},
                    {"schema", c.schema}, {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise_json(const std::vector<std::uint32_t>& ids) { return json{{"op", "unadvertise"}, {"channelIds", ids}}.dump(); }

std::string status_json(int level, const std::string& message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

std::vector<std::uint8_t> message_data_frame(std::uint32_t sub, std::uint64_t t, const std::uint8_t* payload, std::size_t size) {
  std::vector<std::uint8_t> f(13 + size);
  f[0] = 0x01;
  for (int i = 0; i < 4; ++i) f[1 + i] = static_cast<std::uint8_t>(sub >> (8 * i));
  for (int i = 0; i < 8; ++i) f[5 + i] = static_cast<std::uint8_t>(t >> (8 * i));
  if (size) std::copy(payload, payload + size, f.begin() + 13);
  return f;
}

namespace {

std::uint32_t u32(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number_unsigned() || it->get<std::uint64_t>() > 0xffffffffu)
    throw std::invalid_argument(std::string("'") + key + "' must be an unsigned 32-bit integer");
  return static_cast<std::uint32_t>(it->get<std::uint64_t>());
}

}  // namespace

ClientMessage parse_client_text(const std::string& frame) {
  if (frame.size() > kMaxClientFrameBytes) return Refused{"frame of " + std::to_string(frame.size()) + " bytes (limit 64 KiB)"};
  int depth = 0;
  bool too_deep = false;
  json j = json::parse(
      frame,
      [&](int d, json::parse_event_t e, json&) {
        if (e == json::parse_event_t::object_start || e == json::parse_event_t::array_start) too_deep |= d >= kMaxJsonDepth;
        depth = d;
        return !too_deep;
      },
      false);
  if (too_deep) return Refused{"JSON nested deeper than " + std::to_string(kMaxJsonDepth)};
  if (j.is_discarded() || !j.is_object()) return Refused{"not a JSON object"};
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) return Refused{"no 'op'"};
  try {
    if (*op == "subscribe") {
      const auto& subs = j.at("subscriptions");
      if (!subs.is_array()) return Refused{"'subscriptions' must be an array"};
      if (subs.size() > kMaxSubscriptionsPerFrame) return Refused{"more than 256 subscriptions in one frame"};
      Subscribe s;
      for (const json& e : subs) {
        if (!e.is_object()) return Refused{"a subscription must be an object"};
        s.subscriptions.push_back({u32(e, "id"), u32(e, "channelId")});
      }
      return s;
    }
    if (*op == "unsubscribe") {
      const auto& ids = j.at("subscriptionIds");
      if (!ids.is_array()) return Refused{"'subscriptionIds' must be an array"};
      if (ids.size() > kMaxSubscriptionsPerFrame) return Refused{"more than 256 ids in one frame"};
      Unsubscribe u;
      for (const json& e : ids) {
        if (!e.is_number_unsigned() || e.get<std::uint64_t>() > 0xffffffffu) return Refused{"a subscription id must be a u32"};
        u.subscription_ids.push_back(static_cast<std::uint32_t>(e.get<std::uint64_t>()));
      }
      return u;
    }
    if (*op == "advertise" || *op == "unadvertise") return Refused{"the bridge reads only: client publishing is not enabled"};
    return Refused{"unknown op '" + op->get<std::string>() + "'"};
  } catch (const std::exception& e) {
    return Refused{std::string("malformed '") + op->get<std::string>() + "': " + e.what()};
  }
}

}  // namespace pivot::bridge
