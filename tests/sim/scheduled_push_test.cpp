// When a scheduled push lands and what a push spec accepts (pivot/sim/scheduled_push.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pivot/sim/scheduled_push.hpp"
#include "pivot/sim/walking_simulation.hpp"
#include "test_support.hpp"

using namespace pivot;

TEST(PushSpecText, ReadsStepPhaseDirectionAndImpulse) {
  const PushSpec p = parse_push_spec("20,0.25,135,12.5");
  EXPECT_EQ(p.step, 20u);
  EXPECT_DOUBLE_EQ(p.phase, 0.25);
  EXPECT_NEAR(p.direction_rad, 0.75 * M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(p.impulse_ns, 12.5);
  EXPECT_DOUBLE_EQ(p.duration_s, 0.1);
  EXPECT_EQ(p.body, kPhysTorso);
}

TEST(PushSpecText, RefusesWhatIsNotAPush) {
  for (const char* bad : {"", "20,0.25,135", "20,0.25,135,12,1", "20,1,0,10", "20,-0.1,0,10", "2.5,0,0,10", "-1,0,0,10", "20,0,0,5000",
                          "20,0,x,10", "20,0,nan,10", "20,0,0,10N"})
    EXPECT_THROW(parse_push_spec(bad), std::invalid_argument) << bad;
}

TEST(ScheduledPush, LandsThePhaseOfTheLastPeriodAfterTheImpact) {
  const BipedModel& model = test::robot();
  const PlantConfig plant = load_plant_config(YamlReader::from_file(resolve_config("plant.yaml")).child("physics"));
  const ControllerConfig controller = load_controller_config(resolve_config("controller.yaml"));
  const auto w = load_initial_states(resolve_config("initial_states.yaml"), model).at("walking");
  WalkingSimulation sim(model, plant, controller);
  sim.reset(w.stance, w.state);
  const PushSpec spec = parse_push_spec("3,0.5,90,0");  // no force: the walk itself is the clock
  ScheduledPush push(spec, plant.dt());
  EXPECT_FALSE(push.poll(sim.plant(), false));
  std::vector<double> impacts{0.0};
  int pushes = 0;
  while (impacts.size() < 5 && !sim.plant().fallen()) {
    const StepEvents ev = sim.tick();
    if (ev.impact) impacts.push_back(sim.plant().time());
    if (push.poll(sim.plant(), ev.impact)) ++pushes;
  }
  ASSERT_EQ(impacts.size(), 5u);
  EXPECT_EQ(pushes, 1);
  ASSERT_TRUE(push.pushed());
  const double expected = impacts[3] + 0.5 * (impacts[3] - impacts[2]);
  EXPECT_GE(push.push_time() + 0.5 * plant.dt(), expected);
  EXPECT_LT(push.push_time(), expected + plant.dt());
  EXPECT_FALSE(push.poll(sim.plant(), false));  // once
}

TEST(ScheduledPush, AtStepZeroPushesOnTheFirstPoll) {
  const BipedModel& model = test::robot();
  const PlantConfig plant = load_plant_config(YamlReader::from_file(resolve_config("plant.yaml")).child("physics"));
  const ControllerConfig controller = load_controller_config(resolve_config("controller.yaml"));
  const auto w = load_initial_states(resolve_config("initial_states.yaml"), model).at("walking");
  WalkingSimulation sim(model, plant, controller);
  sim.reset(w.stance, w.state);
  ScheduledPush push(parse_push_spec("0,0,0,10"), plant.dt());
  EXPECT_TRUE(push.poll(sim.plant(), false));
  EXPECT_DOUBLE_EQ(push.push_time(), sim.plant().time());
}
