#include "pivot/bridge/access_gate.hpp"

#include <fstream>
#include <stdexcept>

namespace pivot::bridge {

const char* refusal_name(Refusal r) {
  switch (r) {
    case Refusal::None: return "none";
    case Refusal::Token: return "token";
    case Refusal::Origin: return "origin";
    case Refusal::Full: return "full";
  }
  return "?";
}

std::string random_token() {
  std::ifstream rnd("/dev/urandom", std::ios::binary);
  unsigned char b[16];
  if (!rnd.read(reinterpret_cast<char*>(b), sizeof b)) throw std::runtime_error("cannot read /dev/urandom for the bridge's token");
  static const char* hex = "0123456789abcdef";
  std::string t;
  for (unsigned char c : b) t += hex[c >> 4], t += hex[c & 15];
  return t;
}

std::optional<std::string> query_value(const std::string& resource, const std::string& key) {
  const auto q = resource.find('?');
  if (q == std::string::npos) return std::nullopt;
  std::size_t i = q + 1;
  while (i <= resource.size()) {
    const std::size_t end = std::min(resource.find('&', i), resource.size());
    const std::string pair = resource.substr(i, end - i);
    const auto eq = pair.find('=');
    if (pair.substr(0, eq) == key) return eq == std::string::npos ? std::string() : pair.substr(eq + 1);
    i = end + 1;
  }
  return std::nullopt;
}

std::optional<std::string> cookie_value(const std::string& header, const std::string& name) {
  std::size_t i = 0;
  while (i < header.size()) {
    const std::size_t end = std::min(header.find(';', i), header.size());
    std::string pair = header.substr(i, end - i);
    pair.erase(0, pair.find_first_not_of(' '));
    const auto eq = pair.find('=');
    if (eq != std::string::npos && pair.substr(0, eq) == name) return pair.substr(eq + 1);
    i = end + 1;
  }
  return std::nullopt;
}

namespace {
bool same_in_constant_time(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < b.size(); ++i) diff |= static_cast<unsigned char>((i < a.size() ? a[i] : 0) ^ b[i]);
  return diff == 0;
}
}  // namespace

AccessVerdict AccessGate::refuse(Refusal r, std::string why) {
  (r == Refusal::Token ? token_ : r == Refusal::Origin ? origin_ : full_) += 1;
  return {false, r, std::move(why)};
}

AccessVerdict AccessGate::check(const std::string& resource, const std::string& origin, std::size_t open_clients,
                                const std::string& cookie) {
  if (!config_.token.empty()) {
    auto t = query_value(resource, "token");
    if (!t) t = cookie_value(cookie, kTokenCookie);
    if (!t) return refuse(Refusal::Token, "no token (the bridge prints its URL with ?token=... at start)");
    if (!same_in_constant_time(*t, config_.token)) return refuse(Refusal::Token, "wrong token");
  }
  if (!origin.empty() && !config_.origins.count(origin))
    return refuse(Refusal::Origin, "Origin '" + origin.substr(0, 100) + "' is not allowed");
  if (open_clients >= config_.max_clients)
    return refuse(Refusal::Full, "already " + std::to_string(open_clients) + " clients (max " + std::to_string(config_.max_clients) + ")");
  return {true, Refusal::None, ""};
}

bool AccessGate::idle(double opened, double last_subscribed, std::size_t subscriptions, double now) const {
  if (subscriptions > 0) return false;
  const double since = last_subscribed >= 0 ? last_subscribed : opened;
  return now - since > config_.idle_s;
}

std::uint64_t AccessGate::refused(Refusal r) const {
  return r == Refusal::Token ? token_ : r == Refusal::Origin ? origin_ : r == Refusal::Full ? full_ : 0;
}

}  // namespace pivot::bridge
