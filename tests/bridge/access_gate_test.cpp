// Who may use pivot bridge, case by case (common/bridge/include/pivot/bridge/access_gate.hpp).
#include <gtest/gtest.h>

#include "pivot/bridge/access_gate.hpp"

using namespace pivot::bridge;

namespace {
AccessGate gate(std::size_t max_clients = 4) {
  AccessConfig c;
  c.token = "0123456789abcdef0123456789abcdef";
  c.origins = {"http://127.0.0.1:8765", "http://localhost:8765"};
  c.max_clients = max_clients;
  c.idle_s = 60;
  return AccessGate(c);
}
const std::string kGood = "/?token=0123456789abcdef0123456789abcdef";
}  // namespace

TEST(AccessGate, TheTokenIsRandomAndFoundInTheQuery) {
  const std::string a = random_token(), b = random_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_NE(a, b);
  EXPECT_EQ(query_value("/index.html?x=1&token=abc&y", "token"), "abc");
  EXPECT_EQ(query_value("/?token=", "token"), "");
  EXPECT_FALSE(query_value("/index.html", "token"));
  EXPECT_FALSE(query_value("/?tokens=abc", "token"));
}

TEST(AccessGate, AMissingOrWrongTokenIsRefused) {
  AccessGate g = gate();
  EXPECT_EQ(g.check("/", "", 0).refusal, Refusal::Token);
  EXPECT_EQ(g.check("/?token=0123456789abcdef0123456789abcdee", "", 0).refusal, Refusal::Token);
  EXPECT_EQ(g.check("/?token=0123", "", 0).refusal, Refusal::Token) << "a prefix is not the token";
  EXPECT_TRUE(g.check(kGood, "", 0).allowed) << "a program: no Origin, the token";
  EXPECT_EQ(g.refused(Refusal::Token), 3u);
}

TEST(AccessGate, ThePagesCookieCarriesTheToken) {
  AccessGate g = gate();
  EXPECT_EQ(cookie_value("a=1; pivot_bridge_token=xyz; b=2", kTokenCookie), "xyz");
  EXPECT_FALSE(cookie_value("a=1", kTokenCookie));
  EXPECT_TRUE(g.check("/view.js", "", 0, "pivot_bridge_token=0123456789abcdef0123456789abcdef").allowed);
  EXPECT_EQ(g.check("/view.js", "", 0, "pivot_bridge_token=nope").refusal, Refusal::Token);
}

TEST(AccessGate, ABrowsersOriginMustBeTheBridgesOwn) {
  AccessGate g = gate();
  EXPECT_TRUE(g.check(kGood, "http://127.0.0.1:8765", 0).allowed);
  EXPECT_TRUE(g.check(kGood, "http://localhost:8765", 0).allowed);
  const AccessVerdict v = g.check(kGood, "http://evil.example", 0);
  EXPECT_EQ(v.refusal, Refusal::Origin) << "another page in the same browser, even with the token";
  EXPECT_NE(v.reason.find("evil.example"), std::string::npos);
  EXPECT_EQ(g.check(kGood, "null", 0).refusal, Refusal::Origin) << "a sandboxed frame or a file:// page";
}

TEST(AccessGate, ConnectionsAreCappedAndIdleOnesClosed) {
  AccessGate g = gate(2);
  EXPECT_TRUE(g.check(kGood, "", 1).allowed);
  EXPECT_EQ(g.check(kGood, "", 2).refusal, Refusal::Full);
  EXPECT_FALSE(g.idle(0, -1, 0, 59)) << "59 s without a subscription";
  EXPECT_TRUE(g.idle(0, -1, 0, 61));
  EXPECT_FALSE(g.idle(0, -1, 3, 1000)) << "subscribed: a viewer, however long";
  EXPECT_FALSE(g.idle(0, 100, 0, 150)) << "its last subscription ended 50 s ago";
  EXPECT_EQ(g.refused_total(), 1u);
}

TEST(AccessGate, WithoutATokenOnlyTheOriginAndTheCapApply) {
  AccessConfig c;
  c.origins = {"http://127.0.0.1:8765"};
  AccessGate g(c);
  EXPECT_TRUE(g.check("/", "", 0).allowed);
  EXPECT_EQ(g.check("/", "http://evil.example", 0).refusal, Refusal::Origin);
}
