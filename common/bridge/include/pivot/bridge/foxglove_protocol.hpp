#pragma once
// The Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1), server side: the JSON
// messages Pivot's bridge sends, the client messages it understands, and the binary message
// frame. Pure: no sockets. Client input is bounded: a frame above kMaxClientFrameBytes, JSON
// nested deeper than kMaxJsonDepth or more than kMaxSubscriptionsPerFrame entries is refused.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace pivot::bridge {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::size_t kMaxClientFrameBytes = 64 * 1024;
inline constexpr int kMaxJsonDepth = 8;
inline constexpr std::size_t kMaxSubscriptionsPerFrame = 256;

struct Channel {
  std::uint32_t id = 0;
  std::string topic, encoding, schema_name, schema, schema_encoding;
};

// client_publish: the capability "clientPublish" with "cdr" as the supported encoding.
// `dds_security`: how the bridge's participant joined the domain, carried in the metadata so
// the page can show an insecure stack ("secured as identity bridge", "off (--insecure)").
std::string server_info_json(const std::string& name, const std::string& session_id, bool client_publish = false,
                             const std::string& dds_security = "");
std::string advertise_json(const std::vector<Channel>& channels);
std::string unadvertise_json(const std::vector<std::uint32_t>& channel_ids);
// level: 0 info, 1 warning, 2 error.
std::string status_json(int level, const std::string& message);
// Binary frame: op 0x01, subscription id (u32 LE), timestamp ns (u64 LE), payload.
std::vector<std::uint8_t> message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::uint8_t* payload,
                                             std::size_t size);

struct Subscribe {
  struct Entry {
    std::uint32_t id, channel_id;
  };
  std::vector<Entry> subscriptions;
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientAdvertise {  // channels a client will publish on
  struct Entry {
    std::uint32_t id;
    std::string topic, encoding, schema_name;
  };
  std::vector<Entry> channels;
};
struct ClientUnadvertise {
  std::vector<std::uint32_t> channel_ids;
};
struct Refused {  // a client message the bridge does not carry out, and why
  std::string reason;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise, Refused>;

// A text frame from a client (whether publishing is allowed is the session's decision).
ClientMessage parse_client_text(const std::string& frame);

// A binary frame from a client: op 0x01 (message data), its channel id (u32 LE), the payload.
struct ClientData {
  std::uint32_t channel_id = 0;
  std::vector<std::uint8_t> payload;
};
std::variant<ClientData, Refused> parse_client_binary(const std::uint8_t* data, std::size_t size);

}  // namespace pivot::bridge
