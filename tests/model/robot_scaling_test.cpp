// Model error factors (pivot/model/robot_scaling.hpp): what each name scales, what is refused,
// and a plant that differs from the controller's model in the one-process wiring.
#include <gtest/gtest.h>

#include "pivot/model/robot_scaling.hpp"
#include "pivot/sim/walking_simulation.hpp"
#include "test_support.hpp"

using namespace pivot;

namespace {
const PlantConfig& plant_config() {
  static const PlantConfig c = load_plant_config(YamlReader::from_file(resolve_config("plant.yaml")).child("physics"));
  return c;
}
const ControllerConfig& controller_config() {
  static const ControllerConfig c = load_controller_config(resolve_config("controller.yaml"));
  return c;
}
CanonicalState walking_start() { return load_initial_states(resolve_config("initial_states.yaml"), test::robot()).at("walking").state; }
}  // namespace

TEST(RobotScaling, ParsesListsAndRefusesBadTerms) {
  const std::vector<RobotScale> s = parse_robot_scales("torso_mass=1.1,femur_length=0.95");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].parameter, "torso_mass");
  EXPECT_DOUBLE_EQ(s[0].factor, 1.1);
  EXPECT_EQ(to_string(s), "torso_mass=1.1,femur_length=0.95");
  EXPECT_TRUE(parse_robot_scales("").empty());
  for (const char* bad : {"torso_mass", "torso_mass=", "torso_mass=-1", "torso_mass=0", "torso_mass=11", "torso_mass=1.1x",
                          "torso_mass=nan", "head_mass=1.1", "=1"})
    EXPECT_THROW(parse_robot_scales(bad), std::invalid_argument) << bad;
}

TEST(RobotScaling, EachFactorScalesItsParameterAndTheKinematicsFollow) {
  const RobotParameters p = test::robot().params();
  const RobotParameters m = scaled(p, parse_robot_scales("torso_mass=1.1,tibia_mass=0.5"));
  EXPECT_NEAR(m.total_mass(), p.total_mass() + 0.1 * p.torso_mass - p.tibia_mass, 1e-12);
  EXPECT_NEAR(m.torso().inertia(0, 0), 1.1 * p.torso().inertia(0, 0), 1e-12);  // a uniform box: inertia follows the mass
  // A longer femur stretches uniformly: its COM keeps its fraction, the hips rise by the extra length.
  const RobotParameters l = scaled(p, parse_robot_scales("femur_length=1.1"));
  EXPECT_NEAR(l.femur_length, 1.1 * p.femur_length, 1e-12);
  EXPECT_NEAR(l.femur_com / l.femur_length, p.femur_com / p.femur_length, 1e-12);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(kNumQ);
  const double Lf = l.femur_length, Lt = l.tibia_length;
  const double zc =
      (l.torso_mass * (Lf + Lt + l.torso_com_height) + 2 * l.femur_mass * (Lf + Lt - l.femur_com) + 2 * l.tibia_mass * (Lt - l.tibia_com)) /
      l.total_mass();
  EXPECT_NEAR(BipedModel(l).com<double>(zero).z(), zc, 1e-12);
  const RobotParameters h = scaled(p, parse_robot_scales("torso_com_height=1.5,hip_half_width=0.8"));
  EXPECT_NEAR(h.torso_com_height, 1.5 * p.torso_com_height, 1e-12);
  EXPECT_NEAR(h.hip_half_width, 0.8 * p.hip_half_width, 1e-12);
}

// The one-process wiring with a heavier plant torso: the plant's truth (COM, momentum) comes
// from its own model, the controller keeps robot.yaml's, and the two differ.
TEST(RobotScaling, ThePlantSimulatesItsOwnModelAndTheControllerKeepsRobotYaml) {
  const BipedModel& model = test::robot();
  const BipedModel heavy(scaled(model.params(), parse_robot_scales("torso_mass=1.2")));
  WalkingSimulation same(model, plant_config(), controller_config());
  WalkingSimulation error(model, heavy, plant_config(), controller_config());
  const auto start = walking_start();
  same.reset(Leg::Right, start);
  error.reset(Leg::Right, start);
  EXPECT_NEAR(error.plant().model().total_mass(), heavy.total_mass(), 1e-12);
  same.tick();
  error.tick();
  // Same state, different masses: the recorded momentum is the heavier plant's.
  EXPECT_NEAR(error.last().L.norm() / same.last().L.norm(), heavy.total_mass() / model.total_mass(), 0.05);
  // The heavier torso sags the walk: after 300 ticks the two runs are apart.
  for (int i = 0; i < 300; ++i) {
    same.tick();
    error.tick();
  }
  EXPECT_GT((error.plant().state().q - same.plant().state().q).norm(), 1e-3);
}
