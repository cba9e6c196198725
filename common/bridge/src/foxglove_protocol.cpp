#include "pivot/bridge/foxglove_protocol.hpp"

#include <nlohmann/json.hpp>

namespace pivot::bridge {

using nlohmann::json;

std::string server_info_json(const std::string& name, const std::string& session_id, bool client_publish, const std::string& dds_security) {
  const json caps = client_publish ? json::array({"clientPublish"}) : json::array();
  const json encodings = client_publish ? json::array({"cdr"}) : json::array();
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", caps},
              {"supportedEncodings", encodings},
              {"metadata", dds_security.empty() ? json::object() : json{{"dds_security", dds_security}}},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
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
    if (*op == "advertise") {
      const auto& chans = j.at("channels");
      if (!chans.is_array()) return Refused{"'channels' must be an array"};
      if (chans.size() > kMaxSubscriptionsPerFrame) return Refused{"more than 256 channels in one frame"};
      ClientAdvertise a;
      for (const json& c : chans) {
        if (!c.is_object()) return Refused{"a channel must be an object"};
        auto text = [&](const char* key) {
          const auto it = c.find(key);
          if (it == c.end() || !it->is_string() || it->get_ref<const std::string&>().size() > 256)
            throw std::invalid_argument(std::string("'") + key + "' must be a string of at most 256 characters");
          return it->get<std::string>();
        };
        a.channels.push_back({u32(c, "id"), text("topic"), text("encoding"), c.contains("schemaName") ? text("schemaName") : ""});
      }
      return a;
    }
    if (*op == "unadvertise") {
      const auto& ids = j.at("channelIds");
      if (!ids.is_array() || ids.size() > kMaxSubscriptionsPerFrame) return Refused{"'channelIds' must be an array of at most 256"};
      ClientUnadvertise u;
      for (const json& e : ids) {
        if (!e.is_number_unsigned() || e.get<std::uint64_t>() > 0xffffffffu) return Refused{"a channel id must be a u32"};
        u.channel_ids.push_back(static_cast<std::uint32_t>(e.get<std::uint64_t>()));
      }
      return u;
    }
    return Refused{"unknown op '" + op->get<std::string>() + "'"};
  } catch (const std::exception& e) {
    return Refused{std::string("malformed '") + op->get<std::string>() + "': " + e.what()};
  }
}

std::variant<ClientData, Refused> parse_client_binary(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxClientFrameBytes) return Refused{"frame of " + std::to_string(size) + " bytes (limit 64 KiB)"};
  if (size < 5) return Refused{"binary frame shorter than its 5-byte header"};
  if (data[0] != 0x01) return Refused{"unknown binary op " + std::to_string(data[0])};
  ClientData d;
  for (int i = 0; i < 4; ++i) d.channel_id |= static_cast<std::uint32_t>(data[1 + i]) << (8 * i);
  d.payload.assign(data + 5, data + size);
  return d;
}

}  // namespace pivot::bridge
