// Sensor noise (deploy/config/noise/consumer.yaml: 17-bit encoders, a consumer MEMS IMU and its
// AHRS) under the default controller fed by the state estimator (estimator.yaml), one-process
// wiring on plant.yaml's frictional ground (docs/results.md "Sensor noise").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/estimator/estimator_config.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/plant/plant_config_loader.hpp"
#include "pivot/sim/run_statistics.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {

PlantConfig noisy_plant() {
  PlantConfig p = test::plant_physics();
  set_noise_file(p, resolve_config("noise/consumer.yaml"));
  return p;
}

}  // namespace

// The AHRS's tilt: a constant rotation of orientation_bias about the torso's x and y axes (an
// angle of sqrt(2) x the bias between the reported and the true orientation), none about z.
TEST(SensorNoise, TheOrientationBiasTiltsTheImuAboutTheTorsosXAndY) {
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  PlantConfig exact = test::plant_physics(), tilted = exact;
  tilted.noise.orientation_bias = 0.01;
  WalkingSimulation a(robot(), exact, load_controller_config(resolve_config("controller.yaml")));
  WalkingSimulation b(robot(), tilted, load_controller_config(resolve_config("controller.yaml")));
  a.reset(start.stance, start.state);
  b.reset(start.stance, start.state);
  const Eigen::Quaterniond qa = a.plant().sensors().imu_orientation, qb = b.plant().sensors().imu_orientation;
  const Eigen::AngleAxisd d(qa.conjugate() * qb);  // in the torso frame
  EXPECT_NEAR(d.angle(), std::sqrt(2.0) * 0.01, 1e-9);
  EXPECT_NEAR(std::abs(d.axis().x()), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(std::abs(d.axis().y()), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(d.axis().z(), 0.0, 1e-9);
}

TEST(SensorNoise, ANoiseFileWithAnUnknownKeyOrABadValueIsRefusedByName) {
  PlantConfig p = test::plant_physics();
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream(dir + "/noise_bad_key.yaml") << "gyro_stdd: 0.1\n";
    std::ofstream(dir + "/noise_bad_value.yaml") << "orientation_std: 2.0\n";
  }
  try {
    set_noise_file(p, dir + "/noise_bad_key.yaml");
    FAIL() << "an unknown key was taken";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("gyro_stdd"), std::string::npos) << e.what();
  }
  try {
    set_noise_file(p, dir + "/noise_bad_value.yaml");
    FAIL() << "orientation_std 2 rad was taken";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("orientation_std"), std::string::npos) << e.what();
  }
}

// Issue 24's noise check: the default, fed by the estimator on consumer-grade sensors, walks 100
// steps on frictional ground.
TEST(SensorNoise, TheDefaultWalks100StepsOnConsumerSensorsThroughTheEstimator) {
  const PlantConfig plant = noisy_plant();
  ASSERT_TRUE(plant.noise.enabled());
  const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), plant, cc);
  sim.use_estimator(load_estimator_config(YamlReader::from_file(resolve_config("estimator.yaml")).child("estimator")));
  RunStatistics stats(cc.gait, plant.friction_coefficient);
  sim.on_tick = [&](const TickRecord& r) { stats.add_tick(r); };
  sim.reset(start.stance, start.state);
  while (sim.plant().step_index() < 100 && !sim.plant().fallen() && sim.plant().time() < 200) sim.tick();
  std::printf("[ measured ] consumer sensors: %u steps, min F_n %.1f N, max |F_t|/F_n %.3f%s%s\n", sim.plant().step_index(),
              stats.min_normal_force(), stats.max_friction_ratio(), sim.plant().fallen() ? ", fell: " : "",
              sim.plant().fall_reason().c_str());
  EXPECT_FALSE(sim.plant().fallen()) << sim.plant().fall_reason();
  EXPECT_EQ(sim.plant().step_index(), 100u);
}
