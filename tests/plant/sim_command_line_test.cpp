// What a SimControl command line means (common/plant/include/pivot/plant/sim_command_line.hpp).
#include <gtest/gtest.h>

#include "pivot/plant/sim_command_line.hpp"

using namespace pivot;

TEST(SimCommandLine, PushWithForceDurationAndBody) {
  const SimControlSample c = parse_sim_command({"push", "--force", "0,80.5,-1e1", "--duration", "0.1", "--body", "left_tibia"});
  EXPECT_EQ(c.command, SimCommand::Push);
  EXPECT_EQ(c.push_force, Eigen::Vector3d(0, 80.5, -10));
  EXPECT_DOUBLE_EQ(c.push_duration, 0.1);
  EXPECT_EQ(c.push_body, kPhysLeftTibia);
  EXPECT_EQ(parse_sim_command({"push", "--duration", "1", "--force", "1,2,3"}).push_body, kPhysTorso);  // default body
}

TEST(SimCommandLine, PauseResumeResetClock) {
  EXPECT_EQ(parse_sim_command({"pause"}).command, SimCommand::Pause);
  EXPECT_EQ(parse_sim_command({"resume"}).command, SimCommand::Resume);
  const SimControlSample r = parse_sim_command({"reset", "walking_left"});
  EXPECT_EQ(r.command, SimCommand::Reset);
  EXPECT_EQ(r.initial_state, "walking_left");
  EXPECT_EQ(parse_sim_command({"reset"}).initial_state, "");
  const SimControlSample k = parse_sim_command({"clock", "lockstep"});
  EXPECT_EQ(k.command, SimCommand::SetClock);
  ASSERT_TRUE(k.lockstep);
  EXPECT_TRUE(*k.lockstep);
}

TEST(SimCommandLine, EveryMalformedLineIsRefusedWithItsReason) {
  const std::vector<std::vector<std::string>> bad = {
      {},
      {"jump"},
      {"pause", "now"},
      {"push", "--force", "1,2", "--duration", "1"},
      {"push", "--force", "1,2,3,", "--duration", "1"},
      {"push", "--force", "1,2,3x", "--duration", "1"},
      {"push", "--force", "1,nan,3", "--duration", "1"},
      {"push", "--force", "1,2,3", "--duration", "-1"},
      {"push", "--force", "1,2,3", "--duration", "inf"},
      {"push", "--force", "1,2,3"},
      {"push", "--duration", "1"},
      {"push", "--force", "1,2,3", "--duration", "1", "--body", "head"},
      {"push", "--force", "1,2,3", "--duration", "1", "--speed", "2"},
      {"push", "--force"},
      {"clock", "fast"},
      {"reset", "a", "b"},
  };
  for (const auto& w : bad) {
    std::string line;
    for (const auto& x : w) line += x + " ";
    EXPECT_THROW(parse_sim_command(w), std::invalid_argument) << line;
  }
  try {
    parse_sim_command({"push", "--force", "1,2,3", "--duration", "1", "--body", "head"});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("torso"), std::string::npos) << "names the bodies there are: " << e.what();
  }
}
