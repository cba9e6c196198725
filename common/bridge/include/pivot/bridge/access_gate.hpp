#pragma once
// Who may use pivot bridge: the page and the WebSocket need the bridge's token, a browser's
// Origin must be the bridge's own, and connections are capped and closed when idle. Pure: the
// bridge passes in what the request says and the time.
//
// Behaviour, case by case (tests/bridge/access_gate_test.cpp):
//   * The token is random (32 hex digits from the OS), made once per bridge; a request carries
//     it as ?token=... in its resource, or in the cookie the page was served with
//     (kTokenCookie: the page's own scripts and its WebSocket). Compared in constant time; a
//     missing or wrong token is refused (HTTP 403 for the page, no upgrade for the WebSocket).
//   * Origin: a request without one (a program, not a browser) passes on the token alone; one
//     with an Origin passes only if it is one of the allowed origins (the bridge's own
//     http://127.0.0.1:PORT and http://localhost:PORT, plus --allow-origin): any other web page
//     open in a browser on this machine is refused, token or not.
//   * At most max_clients connections; one more is refused.
//   * A connection without a subscription for idle_s is idle: closed (a tab left open on
//     nothing, a scanner that connected and waits).
//   * Every refusal is counted by cause and carries its reason.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>

namespace pivot::bridge {

struct AccessConfig {
  std::string token;              // empty: no token needed (--no-token: a warning at start)
  std::set<std::string> origins;  // allowed Origin values
  std::size_t max_clients = 16;
  double idle_s = 60;
};

inline constexpr const char* kTokenCookie = "pivot_bridge_token";

enum class Refusal { None, Token, Origin, Full };
const char* refusal_name(Refusal r);

struct AccessVerdict {
  bool allowed = false;
  Refusal refusal = Refusal::None;
  std::string reason;
};

// 32 hex digits from /dev/urandom; throws if the OS has none to give.
std::string random_token();
// The value of `key` in a resource's query ("/path?a=1&token=x"), if any.
std::optional<std::string> query_value(const std::string& resource, const std::string& key);
// The value of cookie `name` in a Cookie header ("a=1; pivot_bridge_token=x"), if any.
std::optional<std::string> cookie_value(const std::string& header, const std::string& name);

class AccessGate {
 public:
  explicit AccessGate(AccessConfig config) : config_(std::move(config)) {}

  // A page request or a WebSocket upgrade: `resource` (path and query), its Origin and Cookie
  // headers ("" if none), the connections open now.
  AccessVerdict check(const std::string& resource, const std::string& origin, std::size_t open_clients, const std::string& cookie = "");
  // Whether a connection opened at `opened`, with `subscriptions` now, is idle at `now`
  // (its last subscription ended at `last_subscribed`, or never: < 0).
  bool idle(double opened, double last_subscribed, std::size_t subscriptions, double now) const;

  const AccessConfig& config() const { return config_; }
  std::uint64_t refused(Refusal r) const;
  std::uint64_t refused_total() const { return token_ + origin_ + full_; }

 private:
  AccessVerdict refuse(Refusal r, std::string why);
  AccessConfig config_;
  std::uint64_t token_ = 0, origin_ = 0, full_ = 0;
};

}  // namespace pivot::bridge
