// Authority bound to identities (pivot/dds/authority.hpp): the rank of a JointCommand writer
// comes from its partitions, a heartbeat is its service's only from the partition of its name.
#include <gtest/gtest.h>

#include "pivot/dds/authority.hpp"

using namespace pivot;

TEST(Authority, ACommandWriterIsRankedByItsPartitionNeverByANumber) {
  EXPECT_EQ(dds::command_rank({"primary"}), 2);
  EXPECT_EQ(dds::command_rank({"standby"}), 1);
  EXPECT_EQ(dds::command_rank({"standby", "primary"}), 2);
  EXPECT_EQ(dds::command_rank({""}), 0);  // the default partition: unranked
  EXPECT_EQ(dds::command_rank({}), 0);    // discovery data not known yet
  EXPECT_EQ(dds::command_rank({"Primary", "primary2", "*"}), 0);
}

TEST(Authority, ALaneWritesInThePrimaryPartitionOnlyIfItIsThePrimaryLane) {
  EXPECT_EQ(dds::command_partition(""), "primary");
  EXPECT_EQ(dds::command_partition("a"), "primary");
  EXPECT_EQ(dds::command_partition("b"), "standby");
  EXPECT_EQ(dds::command_partition("c"), "standby");
}

TEST(Authority, AHeartbeatIsItsServicesOnlyFromThePartitionOfItsName) {
  EXPECT_TRUE(dds::heartbeat_authorized("mpc", {"mpc"}));
  EXPECT_TRUE(dds::heartbeat_authorized("mpc", {"estimator", "planner", "mpc"}));  // a composed chain's heartbeat writer
  EXPECT_FALSE(dds::heartbeat_authorized("mpc", {"planner"}));
  EXPECT_FALSE(dds::heartbeat_authorized("mpc", {""}));
  EXPECT_FALSE(dds::heartbeat_authorized("mpc", {"*"}));
  EXPECT_FALSE(dds::heartbeat_authorized("mpc", {}));
  EXPECT_FALSE(dds::heartbeat_authorized("", {""}));
}
