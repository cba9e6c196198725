// libFuzzer: a frame from a WebSocket client of pivot bridge (Foxglove protocol JSON text, or
// a binary client message).
// Anything may be refused; nothing may crash, hang, or escape as an exception, and what is
// accepted stays within the protocol's bounds.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "pivot/bridge/foxglove_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string frame(reinterpret_cast<const char*>(data), size);
  const pivot::bridge::ClientMessage m = pivot::bridge::parse_client_text(frame);
  if (const auto* s = std::get_if<pivot::bridge::Subscribe>(&m))
    if (s->subscriptions.size() > pivot::bridge::kMaxSubscriptionsPerFrame) std::abort();
  if (const auto* u = std::get_if<pivot::bridge::Unsubscribe>(&m))
    if (u->subscription_ids.size() > pivot::bridge::kMaxSubscriptionsPerFrame) std::abort();
  if (const auto* a = std::get_if<pivot::bridge::ClientAdvertise>(&m))
    if (a->channels.size() > pivot::bridge::kMaxSubscriptionsPerFrame) std::abort();
  // The same bytes as a binary frame (client message data).
  const auto b = pivot::bridge::parse_client_binary(data, size);
  if (const auto* d = std::get_if<pivot::bridge::ClientData>(&b))
    if (d->payload.size() + 5 != size) std::abort();
  return 0;
}
