// The impact answered before it happens (common/controller/include/pivot/controller/impact_anticipation.hpp),
// checked against the ODE plant: the anticipated answer against the controller's real answer to
// the first sample after each impact.
#include <gtest/gtest.h>

#include <cstdio>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/controller/impact_anticipation.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/sim/walking_simulation.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

TEST(ImpactAnticipation, NoImpactFarFromTheGroundOrWithTheFootRisingOrWhenOff) {
  const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  ImpactAnticipation a(robot(), cc, 0.002);
  const auto walking = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  const CanonicalState& s = walking.state;  // just after an impact: the trailing foot lifting
  EXPECT_GT(robot().swing_foot_velocity<double>(s.q, s.qd).z(), 0) << "the initial state's swing foot rises";
  EXPECT_FALSE(a.time_to_impact(s.q, s.qd));
  EXPECT_FALSE(a.answer(walking.stance, 0, s.q, s.qd, cc.gait));
  Eigen::VectorXd qd = -s.qd;  // the same posture, the foot descending: the ground is reached when z / -z' elapses
  const double z = robot().swing_foot<double>(s.q).z(), zd = robot().swing_foot_velocity<double>(s.q, qd).z();
  ASSERT_LT(zd, 0);
  ImpactAnticipation wide(robot(), cc, 0.02);
  const auto t = wide.time_to_impact(s.q, qd);
  if (z / -zd <= 0.02) {
    ASSERT_TRUE(t);
    EXPECT_NEAR(*t, std::max(0.0, z / -zd), 1e-12);
  } else {
    EXPECT_FALSE(t);
  }
  ImpactAnticipation off(robot(), cc, 0.0);
  EXPECT_FALSE(off.time_to_impact(s.q, qd));
  EXPECT_THROW(ImpactAnticipation(robot(), cc, -1e-3), std::invalid_argument);
}

TEST(ImpactAnticipation, TheAnticipatedAnswerIsCloseToTheControllersAnswerAfterEachImpact) {
  const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  const auto walking = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), PlantConfig{}, cc);
  sim.reset(walking.stance, walking.state);
  ImpactAnticipation a(robot(), cc, 0.005);
  std::optional<ImpactAnticipation::Answer> last;  // from the newest sample, as the MPC service sends it
  std::vector<JointVector> earlier;                // every anticipation of this step (a lane that fell behind sends one of these)
  int impacts = 0, anticipated = 0, answers = 0, max_answers_per_step = 0;
  double worst = 0, worst_damping = 0, worst_ratio = 0, worst_earliest = 0;
  const double damping_gain = 10;  // the plant's safe damping (plant.yaml), what the plant applies without an anticipation
  while (impacts < 12) {
    const CanonicalState s = sim.plant().state();
    const Leg stance = sim.plant().frame().stance;
    last = a.answer(stance, sim.plant().step_index(), s.q, s.qd, cc.gait);
    if (last) ++answers, earlier.push_back(last->torque);
    const StepEvents ev = sim.tick();
    ASSERT_FALSE(ev.fell) << sim.plant().fall_reason();
    if (!ev.impact) continue;
    ++impacts;
    max_answers_per_step = std::max(max_answers_per_step, answers);
    answers = 0;
    const std::vector<JointVector> step_answers = std::move(earlier);
    earlier.clear();
    // The first sample after the impact, and the controller's answer to it.
    const CanonicalState after = sim.plant().state();
    const Leg new_stance = sim.plant().frame().stance;
    sim.tick();
    const JointVector answer = physical_from_actuated(sim.last().u, new_stance);
    if (!last) continue;
    ++anticipated;
    EXPECT_EQ(last->stance, new_stance);
    const double err = (last->torque - answer).cwiseAbs().maxCoeff();
    const JointVector damping = -damping_gain * physical_from_actuated(after.qd.tail(6), new_stance);
    const double err_damping = (damping - answer).cwiseAbs().maxCoeff();
    worst = std::max(worst, err);
    worst_damping = std::max(worst_damping, err_damping);
    worst_ratio = std::max(worst_ratio, err / err_damping);
    for (const JointVector& e : step_answers) worst_earliest = std::max(worst_earliest, (e - answer).cwiseAbs().maxCoeff() / err_damping);
    EXPECT_LT((last->state.qd - after.qd).cwiseAbs().maxCoeff(), 0.5) << "the predicted post-impact velocities";
  }
  std::printf(
      "[ measured ] %d impacts, %d anticipated from the sample before; anticipated vs real answer max %.2f N m "
      "(damping vs real answer max %.1f N m; worst ratio %.3f, %.3f for the earliest of the horizon); at most %d samples of a step "
      "carried one\n",
      impacts, anticipated, worst, worst_damping, worst_ratio, worst_earliest, max_answers_per_step);
  EXPECT_EQ(anticipated, impacts) << "every impact foreseen from the sample just before it";
  EXPECT_LE(max_answers_per_step, 6) << "only the last samples before an impact (a 5 ms horizon at 1 ms samples), none at a step's start";
  EXPECT_GE(max_answers_per_step, 4);
  EXPECT_LT(worst_earliest, 0.25) << "even the anticipation from 5 ms before the impact is far closer to the answer than damping";
  EXPECT_LT(worst_ratio, 0.1) << "the anticipation is at least ten times closer to the answer than damping";
}
