// What the MPC answers each paired sample with, case by case (common/controller,
// pivot/controller/mpc_responder.hpp): damping for a missing, bad or foreign reference (and the
// degraded state it starts), torque otherwise, with the step start taken from the step's first
// state before the planner's reference of a new step is here.
#include <gtest/gtest.h>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/controller/mpc_responder.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {

struct Walking {
  ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  InitialState initial = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  RobotStateSample state() const {
    RobotStateSample s;
    s.sensor_seq = 41;
    s.stamp_ns = 1'000'000'000;
    s.stance = initial.stance;
    s.step_index = 3;
    s.q = initial.state.q;
    s.qd = initial.state.qd;
    s.valid = true;
    return s;
  }
  // The planner's reference of `s`'s step, as the planner service publishes it.
  GaitReferenceSample reference(const RobotStateSample& s) const {
    GaitPlannerStage planner(robot(), cc.gait);
    GaitReferenceSample r;
    r.sensor_seq = s.sensor_seq;
    r.step_index = s.step_index;
    r.stance = s.stance;
    r.plan = planner.update(s.stamp_ns * 1e-9, s.step_index, s.q, s.qd);
    r.params = cc.gait;
    r.start = planner.step_start();
    return r;
  }
  MpcResponder responder(ReferencePairing pairing = ReferencePairing::StepStart) const {
    return MpcResponder(robot(), cc, {"mpc-test", 12.5, pairing, 0.0});
  }
};

}  // namespace

TEST(MpcResponder, NoReferenceWithinTheTimeoutIsADampingAnswerAndStartsDegraded) {
  const Walking w;
  MpcResponder r = w.responder();
  const MpcResponse a = r.respond(w.state(), std::nullopt, 40, false, std::nullopt, 7);
  EXPECT_EQ(a.command.mode, CommandMode::Damping);
  EXPECT_DOUBLE_EQ(a.command.damping_gain, 12.5);
  EXPECT_EQ(a.command.sensor_seq, 41u);
  EXPECT_EQ(a.command.stamp_ns, 7) << "the injected clock";
  EXPECT_EQ(a.command.sender, "mpc-test");
  EXPECT_NE(a.damping_reason.find("no GaitReference for sensor sample 40 within the timeout"), std::string::npos) << a.damping_reason;
  EXPECT_FALSE(a.input_rejected) << "a timeout is not a refused input";
  EXPECT_FALSE(a.control);
  EXPECT_EQ(a.change, MpcResponse::Change::Degraded);
  EXPECT_TRUE(r.degraded());
  const MpcResponse b = r.damping(42, Leg::Right, "RobotState 42: non-finite q", 8);
  EXPECT_EQ(b.change, MpcResponse::Change::None) << "already degraded: logged once";
  EXPECT_EQ(b.command.seq, a.command.seq + 1) << "one counter for every answer";
  EXPECT_EQ(r.damping_answers(), 2u);
}

TEST(MpcResponder, AReferenceWithAProblemOrForAnotherStepOrStanceIsRefused) {
  const Walking w;
  const RobotStateSample s = w.state();
  {
    MpcResponder r = w.responder();
    const MpcResponse a = r.respond(s, w.reference(s), 41, true, std::string("non-finite plan"), 0);
    EXPECT_EQ(a.command.mode, CommandMode::Damping);
    EXPECT_TRUE(a.input_rejected);
    EXPECT_NE(a.damping_reason.find("GaitReference 41: non-finite plan"), std::string::npos) << a.damping_reason;
  }
  GaitReferenceSample other_step = w.reference(s), other_stance = w.reference(s);
  other_step.step_index = s.step_index + 1;
  other_stance.stance = other(s.stance);
  for (const GaitReferenceSample& ref : {other_step, other_stance}) {
    MpcResponder r = w.responder();
    const MpcResponse a = r.respond(s, ref, 41, true, std::nullopt, 0);
    EXPECT_EQ(a.command.mode, CommandMode::Damping);
    EXPECT_TRUE(a.input_rejected);
    EXPECT_NE(a.damping_reason.find("is for another step/stance"), std::string::npos) << a.damping_reason;
  }
  MpcResponder r = w.responder();  // not its own step's reference (the previous step's, pairing by step start): accepted
  EXPECT_EQ(r.respond(s, other_step, 41, false, std::nullopt, 0).command.mode, CommandMode::Torque);
}

TEST(MpcResponder, AGoodReferenceIsATorqueAnswerThatEndsDegradedMode) {
  const Walking w;
  const RobotStateSample s = w.state();
  MpcResponder r = w.responder();
  r.damping(40, s.stance, "RobotState 40: stale", 0);
  const MpcResponse a = r.respond(s, w.reference(s), 41, true, std::nullopt, 9);
  ASSERT_EQ(a.command.mode, CommandMode::Torque);
  ASSERT_TRUE(a.control);
  EXPECT_TRUE(a.damping_reason.empty());
  EXPECT_EQ(a.change, MpcResponse::Change::Recovered);
  EXPECT_FALSE(r.degraded());
  EXPECT_TRUE(a.command.torque.allFinite());
  EXPECT_LE(a.command.torque.cwiseAbs().maxCoeff(), w.cc.gait.u_max + 1e-9);
  EXPECT_GT(a.command.torque.cwiseAbs().maxCoeff(), 1.0) << "a walking state needs torque";
  EXPECT_FALSE(a.command.impact_torque) << "anticipation off (0 s)";
}

TEST(MpcResponder, BeforeTheStepsReferenceTheStepStartIsTheStepsFirstState) {
  const Walking w;
  const RobotStateSample s = w.state();
  GaitReferenceSample own = w.reference(s);
  own.start = WalkingController::step_start_of(robot(), s.stamp_ns * 1e-9, s.q);  // the start a reference of this step carries
  GaitReferenceSample previous = own;                                             // the previous step's reference: another start
  previous.step_index = s.step_index - 1;
  previous.start.xc_plus += 0.05;
  MpcResponder with_own = w.responder(), before_own = w.responder();
  const MpcResponse a = with_own.respond(s, own, 41, true, std::nullopt, 0);
  const MpcResponse b = before_own.respond(s, previous, 40, false, std::nullopt, 0);
  ASSERT_EQ(a.command.mode, CommandMode::Torque);
  ASSERT_EQ(b.command.mode, CommandMode::Torque);
  EXPECT_LT((a.command.torque - b.command.torque).cwiseAbs().maxCoeff(), 1e-9)
      << "the previous step's start is not used: the plan is from this step's first state";
  GaitReferenceSample shifted = own;  // the check can fail: another start gives another answer
  shifted.start = previous.start;
  MpcResponder with_shifted = w.responder();
  EXPECT_GT((with_shifted.respond(s, shifted, 41, true, std::nullopt, 0).command.torque - a.command.torque).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(before_own.local_starts(), 1u);
  EXPECT_EQ(with_own.local_starts(), 0u);
}

TEST(MpcResponder, ARepublishedSampleGetsItsFirstAnswerAgain) {
  const Walking w;
  const RobotStateSample s = w.state();
  MpcResponder r = w.responder();
  EXPECT_EQ(r.repeat_of(s.sensor_seq), nullptr) << "nothing answered yet";
  const MpcResponse a = r.respond(s, w.reference(s), 41, true, std::nullopt, 5);
  const JointCommandSample* again = r.repeat_of(s.sensor_seq);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->seq, a.command.seq) << "the same command, not a new one";
  EXPECT_EQ(again->torque, a.command.torque);
  EXPECT_EQ(r.repeats(), 1u);
  EXPECT_EQ(r.repeat_of(s.sensor_seq + 1), nullptr) << "a newer sample is answered anew";
  EXPECT_EQ(r.repeat_of(s.sensor_seq - 1), nullptr) << "an older one is not the newest answered";
  r.damping(s.sensor_seq + 1, s.stance, "stale", 6);
  ASSERT_NE(r.repeat_of(s.sensor_seq + 1), nullptr) << "a damping answer is remembered too";
  EXPECT_EQ(r.repeat_of(s.sensor_seq + 1)->mode, CommandMode::Damping);
}
