// An added sensor->command delay in the one-process wiring (pivot::CommandDelay): each answer
// reaches the plant N ticks after its sample and the plant's arbiter decides, as the plant
// service does. The delay tolerance of the default controller on plant.yaml's frictional
// ground (docs/results.md "Delay tolerance"): 100 steps at 5 ms.
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/controller/mpc_service_config.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/plant/plant_service_config.hpp"
#include "pivot/sim/run_statistics.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {

CommandDelay delay_of(int ticks) {
  CommandDelay d;
  d.ticks = ticks;
  d.arbiter = load_plant_service_config(resolve_config("plant.yaml")).arbiter;
  d.anticipation_s = load_mpc_service_config(resolve_config("mpc.yaml")).impact_anticipation_s;
  return d;
}

struct DelayedWalk {
  unsigned steps = 0;
  bool fallen = false;
  std::string reason;
  ArbiterCounters counters;
};

DelayedWalk walk(int ticks, unsigned steps) {
  const PlantConfig plant = test::plant_physics();
  const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), plant, cc);
  sim.set_command_delay(delay_of(ticks));
  sim.reset(start.stance, start.state);
  while (sim.plant().step_index() < steps && !sim.plant().fallen() && sim.plant().time() < 2.0 * steps) sim.tick();
  DelayedWalk w{sim.plant().step_index(), sim.plant().fallen(), sim.plant().fall_reason(), *sim.command_counters()};
  std::printf("[ measured ] %d ms: %u steps%s%s; damping ticks %llu (watchdog %llu, previous stance %llu), impacts anticipated %llu\n",
              ticks, w.steps, w.fallen ? ", fell: " : "", w.reason.c_str(),
              static_cast<unsigned long long>(w.counters.watchdog_ticks + w.counters.stance_ticks),
              static_cast<unsigned long long>(w.counters.watchdog_ticks), static_cast<unsigned long long>(w.counters.stance_ticks),
              static_cast<unsigned long long>(w.counters.anticipated_impacts));
  return w;
}

}  // namespace

// The first answer reaches the plant `ticks` ticks after the first sample: until then the plant
// holds its state (the service's Hold), then it steps on the answer to sample 0.
TEST(CommandDelay, ThePlantHoldsUntilTheFirstAnswerArrives) {
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), test::plant_physics(), load_controller_config(resolve_config("controller.yaml")));
  sim.set_command_delay(delay_of(3));
  sim.reset(start.stance, start.state);
  for (int k = 0; k < 3; ++k) {
    sim.tick();
    EXPECT_EQ(sim.plant().time(), 0.0) << "tick " << k << ": no answer at the plant yet";
  }
  sim.tick();
  EXPECT_GT(sim.plant().time(), 0.0);
  EXPECT_EQ(sim.command_counters()->accepted, 1u);  // the answer to sample 0
  EXPECT_EQ(sim.command_counters()->watchdog_ticks, 0u);
}

TEST(CommandDelay, ABadDelayIsRefused) {
  WalkingSimulation sim(robot(), test::plant_physics(), load_controller_config(resolve_config("controller.yaml")));
  CommandDelay d = delay_of(-1);
  EXPECT_THROW(sim.set_command_delay(d), std::invalid_argument);
  d = delay_of(2);
  d.anticipation_s = -1;
  EXPECT_THROW(sim.set_command_delay(d), std::invalid_argument);
  EXPECT_EQ(sim.command_counters(), nullptr) << "no delay set";
}

// Issue 24's delay-tolerance check: the default walks 100 steps with every answer 5 ms late.
TEST(CommandDelay, TheDefaultWalks100StepsWithAnswers5msLate) {
  const DelayedWalk w = walk(5, 100);
  EXPECT_FALSE(w.fallen) << w.reason;
  EXPECT_EQ(w.steps, 100u);
  EXPECT_EQ(w.counters.watchdog_ticks, 0u) << "5 ms is well inside the 20 ms command timeout";
}
