// The live view's service table, case by case (common/viz/include/pivot/viz/service_table.hpp).
#include <gtest/gtest.h>

#include "pivot/viz/service_table.hpp"

using namespace pivot::viz;

namespace {
Heartbeat beat(const std::string& name, int pid, const std::string& state = "RUNNING", double uptime = 1) {
  Heartbeat h;
  h.name = name;
  h.pid = pid;
  h.state = state;
  h.uptime_s = uptime;
  return h;
}
}  // namespace

TEST(ServiceTable, TheNewestHeartbeatOfEachNameIsItsRow) {
  ServiceTable t;
  t.heartbeat(beat("mpc", 10, "READY"), 0.0);
  t.heartbeat(beat("mpc", 10, "RUNNING", 2), 0.5);
  t.heartbeat(beat("plant", 11), 0.6);
  const auto rows = t.rows(0.7);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows.at("mpc").state, "RUNNING");
  EXPECT_NEAR(rows.at("mpc").age_s, 0.2, 1e-12);
  EXPECT_NEAR(rows.at("mpc").uptime_s, 2.2, 1e-12);
  EXPECT_EQ(rows.at("mpc").restarts, 0u);
  EXPECT_EQ(rows.at("mpc").since_restart_s, -1);
}

TEST(ServiceTable, AnotherPidUnderAKnownNameIsARestart) {
  ServiceTable t;
  t.heartbeat(beat("mpc-b", 10), 0.0);
  t.heartbeat(beat("mpc-b", 22, "STARTING", 0.1), 3.0);
  t.heartbeat(beat("mpc-b", 22), 3.5);
  t.heartbeat(beat("mpc-b", 31), 9.0);
  const auto rows = t.rows(10.0);
  EXPECT_EQ(rows.at("mpc-b").restarts, 2u);
  EXPECT_EQ(rows.at("mpc-b").pid, 31);
  EXPECT_NEAR(rows.at("mpc-b").since_restart_s, 1.0, 1e-12);
  EXPECT_EQ(t.restarts(), 2u);
}

TEST(ServiceTable, AHelperStartedAgainIsCountedApartFromTheServicesOwnRestarts) {
  ServiceTable t;
  Heartbeat h = beat("plant", 10);
  t.heartbeat(h, 0.0);
  h.helper_restarts = 2;  // the plant started its command relay again twice; the plant itself never
  t.heartbeat(h, 1.0);
  const auto rows = t.rows(1.0);
  EXPECT_EQ(rows.at("plant").restarts, 0u);
  EXPECT_EQ(rows.at("plant").helper_restarts, 2u);
  EXPECT_EQ(t.restarts(), 2u);
}

TEST(ServiceTable, ASilentRowIsShownSilentThenForgotten) {
  ServiceTableConfig c;
  c.silent_s = 1.5;
  c.forget_s = 10;
  ServiceTable t(c);
  t.heartbeat(beat("estimator", 5), 0.0);
  EXPECT_EQ(t.rows(1.0).at("estimator").state, "RUNNING");
  EXPECT_EQ(t.rows(2.0).at("estimator").state, "SILENT") << "stopped or hung: its last word was RUNNING";
  EXPECT_TRUE(t.rows(11.0).empty());
  t.heartbeat(beat("estimator", 6), 12.0);
  EXPECT_EQ(t.rows(12.0).at("estimator").restarts, 0u) << "forgotten with its row";
}

TEST(ServiceTable, BeyondMaxServicesTheStalestRowIsReplaced) {
  ServiceTableConfig c;
  c.max_services = 2;
  ServiceTable t(c);
  t.heartbeat(beat("a", 1), 0.0);
  t.heartbeat(beat("b", 2), 1.0);
  t.heartbeat(beat("c", 3), 2.0);
  const auto rows = t.rows(2.0);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(rows.count("a"));
  EXPECT_TRUE(rows.count("c"));
}
