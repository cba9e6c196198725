// Walking speed as a gait parameter (gait_speed.hpp) and what `pivot gait` words mean
// (gait_command_line.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "pivot/controller/gait_command_line.hpp"
#include "pivot/controller/gait_speed.hpp"
#include "pivot/controller/lip.hpp"
#include "pivot/controller/walking_controller.hpp"

using namespace pivot;

TEST(GaitSpeed, TheLipSpeedOfThePapersGaitByHand) {
  const GaitParameters g;  // x* = -0.18, L_y* = 0.70, L_y- = 0.75, z0 = 0.7
  const double g0 = 9.81, lambda = std::sqrt(g0 / g.z0);
  // Orbital energy (L_y/m)^2/(g z0) - x^2 is conserved [PA eq. 25].
  const double xL = std::sqrt((g.Ly_minus * g.Ly_minus - g.Ly_star * g.Ly_star) / (g0 * g.z0) + g.x_star * g.x_star);
  // x(t) = a e^{lambda t} + b e^{-lambda t}; the time from (x*, L_y*) to (xL, L_y-) [PA eq. 24].
  const double c = std::sqrt(g0 * g.z0);
  const double T = -std::log((xL * c - g.Ly_minus) / (g.x_star * c - g.Ly_star)) / lambda;
  EXPECT_NEAR(lip_speed(g, g0), (xL - g.x_star) / T, 1e-12);
  EXPECT_GT(lip_speed(g, g0), 0.5);
  EXPECT_LT(lip_speed(g, g0), 1.2);
}

TEST(GaitSpeed, ASpeedIsReachedByScalingBothMomenta) {
  const GaitParameters g;
  for (double v : {0.5, 0.7, 1.0, 1.2}) {
    const GaitParameters s = with_lip_speed(g, v, 9.81);
    EXPECT_NEAR(lip_speed(s, 9.81), v, 1e-9) << v;
    EXPECT_NEAR(s.Ly_minus / s.Ly_star, g.Ly_minus / g.Ly_star, 1e-12);
    EXPECT_EQ(s.x_star, g.x_star);
  }
  EXPECT_GT(with_lip_speed(g, 1.0, 9.81).Ly_star, with_lip_speed(g, 0.7, 9.81).Ly_star);
  EXPECT_THROW(with_lip_speed(g, 50, 9.81), std::invalid_argument);
  EXPECT_THROW(with_lip_speed(g, -1, 9.81), std::invalid_argument);
}

TEST(GaitCommandLine, ChangesOnlyWhatIsNamedAndSpeedLast) {
  GaitParameters in_force;
  in_force.yc_d = 0.11;
  const GaitParameters a = parse_gait_command({"--x-star", "-0.17", "--zs-max", "0.06"}, in_force, 9.81);
  EXPECT_DOUBLE_EQ(a.x_star, -0.17);
  EXPECT_DOUBLE_EQ(a.zs_max, 0.06);
  EXPECT_DOUBLE_EQ(a.yc_d, 0.11);  // kept from the parameters in force
  EXPECT_DOUBLE_EQ(a.Ly_star, in_force.Ly_star);
  const GaitParameters b = parse_gait_command({"--speed", "1.0", "--x-star", "-0.2"}, in_force, 9.81);
  EXPECT_NEAR(lip_speed(b, 9.81), 1.0, 1e-9);  // reached with the new x*
  EXPECT_DOUBLE_EQ(b.x_star, -0.2);
}

TEST(GaitCommandLine, EveryMalformedLineIsRefusedWithItsReason) {
  const GaitParameters g;
  for (const std::vector<std::string>& w : std::vector<std::vector<std::string>>{{},
                                                                                 {"--speed"},
                                                                                 {"--speed", "fast"},
                                                                                 {"--speed", "1.0x"},
                                                                                 {"--speed", "nan"},
                                                                                 {"--walk", "1"},
                                                                                 {"--z0", "2.0"},
                                                                                 {"--x-star", "0.1"},
                                                                                 {"--speed", "40"}}) {
    EXPECT_THROW(parse_gait_command(w, g, 9.81), std::invalid_argument) << (w.empty() ? "(empty)" : w[0]);
  }
}

TEST(GaitParameters, EveryParameterHasAnUpperBound) {
  const GaitParameters ok;
  EXPECT_NO_THROW(ok.validate());
  auto refused = [&](auto set, const char* name) {
    GaitParameters g = ok;
    set(g);
    try {
      g.validate();
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  refused([](GaitParameters& g) { g.Ly_star = 1e6; }, "Ly_star");
  refused([](GaitParameters& g) { g.Ly_minus = 3; }, "Ly_minus");
  refused([](GaitParameters& g) { g.Lx_d = 50; }, "Lx_d");
  refused([](GaitParameters& g) { g.rho = 1e9; }, "rho");
  refused([](GaitParameters& g) { g.u_max = 1e5; }, "u_max");
  refused([](GaitParameters& g) { g.lateral_gain = 100; }, "lateral_gain");
  for (const std::vector<std::string>& w : std::vector<std::vector<std::string>>{{"--ly-star", "1e6"}, {"--rho", "1e9"}, {"--lx-d", "50"}})
    EXPECT_THROW(parse_gait_command(w, ok, 9.81), std::invalid_argument) << w[0];
}

TEST(GaitParameters, TheTorqueBoundIsNoHigherThanTheRobotsLimit) {
  RobotParameters robot;
  robot.torque_limit = 250;
  const BipedModel model(robot);
  GaitPlannerStage planner(model, GaitParameters{});
  GaitParameters g;
  g.u_max = 300;
  EXPECT_NO_THROW(g.validate()) << "in range for some robot";
  try {
    planner.set_gait(g);
    ADD_FAILURE() << "u_max 300 accepted on a 250 N m robot";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot's limit"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(planner.gait().u_max, GaitParameters{}.u_max) << "the gait in force is kept";
}

// Parameters in range but without a nominal orbit (found by fuzz_gait_parameters: L_y* 0.4 with
// x* -0.18 never carries the LIP over the pivot, and the capture law's nominal step time was NaN):
// the planner stage refuses them, by name, and keeps the gait in force.
TEST(GaitParameters, AGaitWithoutANominalOrbitIsRefusedByName) {
  const BipedModel model{RobotParameters{}};
  GaitPlannerStage planner(model, GaitParameters{});
  const auto refused = [&](GaitParameters g, const char* name) {
    EXPECT_NO_THROW(g.validate()) << name << ": each number is in its range";
    try {
      planner.set_gait(g);
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  GaitParameters slow;
  slow.Ly_star = 0.4;  // below sqrt(g z0) |x*| = 0.47
  refused(slow, "'Ly_star'");
  GaitParameters early;
  early.Ly_star = 0.9;
  early.Ly_minus = 0.5;  // below the momentum over the pivot, sqrt(0.81 - 0.22) = 0.77
  refused(early, "'Ly_minus'");
  EXPECT_DOUBLE_EQ(planner.gait().Ly_star, GaitParameters{}.Ly_star) << "the gait in force is kept";
  EXPECT_NO_THROW(GaitParameters{}.validate_orbit(9.81));
}
