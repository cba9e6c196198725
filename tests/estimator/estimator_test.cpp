// The state estimator from sensors only: exact without noise, bounded RMS errors with the
// plant's sensor noise on, stance switching with the contacts, bad input rejected.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "pivot/plant/ode_plant.hpp"
#include "pivot/sim/walking_simulation.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {
const CanonicalState& walking_state() {
  static const CanonicalState s = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking").state;
  return s;
}
}  // namespace

TEST(Estimator, RecoversTheStateFromSensorsWithoutNoise) {
  std::mt19937 rng(61);
  OdePlant plant(robot(), PlantConfig{});
  for (Leg stance : {Leg::Right, Leg::Left})
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = test::random_posture(rng), qd = test::random_velocity(rng);
      StanceFrame f;
      f.stance = stance;
      f.heading = 0.5 * k;
      plant.reset(f, q, qd);
      StateEstimator est(robot(), EstimatorConfig{}, stance);
      const Estimate e = est.update(plant.sensors());
      ASSERT_TRUE(e.valid) << e.reason;
      EXPECT_EQ(e.stance, stance);
      EXPECT_LT((e.state.q - q).norm(), 1e-9);
      EXPECT_LT((e.state.qd - qd).norm(), 1e-9);
    }
}

TEST(Estimator, TracksStanceAndStateWhileWalkingWithSensorNoise) {
  PlantConfig pc;
  pc.noise.encoder_resolution = 2 * M_PI / (1 << 17);  // 17-bit encoders
  pc.noise.encoder_velocity_std = 0.02;
  pc.noise.gyro_std = 0.01;
  pc.noise.gyro_bias = 0.002;
  pc.noise.accel_std = 0.05;
  EstimatorConfig ec;
  ec.velocity_cutoff_hz = 200;
  ec.encoder_resolution = pc.noise.encoder_resolution;
  ec.encoder_velocity_std = pc.noise.encoder_velocity_std;
  ec.gyro_std = pc.noise.gyro_std;
  const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  WalkingSimulation sim(robot(), pc, cc);
  sim.use_estimator(ec);
  sim.reset(Leg::Right, walking_state());
  StateEstimator probe(robot(), ec, Leg::Right);  // an independent copy to compare with truth
  Eigen::VectorXd se_q = Eigen::VectorXd::Zero(kNumQ), se_qd = Eigen::VectorXd::Zero(kNumQ);
  int n = 0, stance_errors = 0;
  while (sim.plant().step_index() < 30 && !sim.plant().fallen()) {
    const Estimate e = probe.update(sim.plant().sensors());
    const CanonicalState truth = sim.plant().state();
    if (e.stance != sim.plant().frame().stance || e.step_index != sim.plant().step_index())
      ++stance_errors;
    else {
      se_q += (e.state.q - truth.q).cwiseAbs2();
      se_qd += (e.state.qd - truth.qd).cwiseAbs2();
      ++n;
    }
    sim.tick();
  }
  ASSERT_FALSE(sim.plant().fallen()) << "walking with sensor noise: " << sim.plant().fall_reason();
  EXPECT_EQ(stance_errors, 0);
  const Eigen::VectorXd rms_q = (se_q / n).cwiseSqrt(), rms_qd = (se_qd / n).cwiseSqrt();
  std::printf(
      "[ measured ] estimator RMS over %d samples, 30 steps with noise:\n  q  [rad]   %s\n  qd [rad/s] %s\n", n,
      [&] {
        std::ostringstream o;
        o << rms_q.transpose();
        return o.str();
      }()
          .c_str(),
      [&] {
        std::ostringstream o;
        o << rms_qd.transpose();
        return o.str();
      }()
          .c_str());
  EXPECT_LT(rms_q.maxCoeff(), 1e-4);
  EXPECT_LT(rms_qd.maxCoeff(), 0.05);
}

TEST(Estimator, RejectsBadSensorData) {
  StateEstimator est(robot(), EstimatorConfig{}, Leg::Right);
  SensorSample s;
  s.joint_velocity(2) = std::nan("");
  Estimate e = est.update(s);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.reason.find("non-finite"), std::string::npos);
  SensorSample s2;
  s2.imu_orientation.coeffs() << 0.5, 0.5, 0.5, 0.9;
  e = est.update(s2);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.reason.find("unit quaternion"), std::string::npos);
}

TEST(Estimator, TheSwingFootTakesStanceOnlyOnceItHasLeftTheGroundAndTheStanceLastedItsMinimum) {
  // On frictional ground the trailing foot stays loaded for a few samples after an impact, and on
  // stiff ground it can bounce back: it must not take stance back. Right stance; the left foot is
  // the swing foot.
  StateEstimator est(robot(), EstimatorConfig{}, Leg::Right);
  const int min_stance = static_cast<int>(EstimatorConfig{}.min_stance_s * EstimatorConfig{}.sample_rate_hz);  // samples
  SensorSample both;
  both.foot_contact[0] = both.foot_contact[1] = true;
  both.foot_normal_force[0] = both.foot_normal_force[1] = 300;
  EXPECT_FALSE(est.update(both).stance_switched) << "the swing foot has not left the ground since the start";
  SensorSample right_only = both;
  right_only.foot_contact[1] = false;
  right_only.foot_normal_force[1] = 0;
  EXPECT_FALSE(est.update(right_only).stance_switched);
  EXPECT_FALSE(est.update(both).stance_switched) << "back within min_stance_s of the stance's start: a bounce";
  for (int k = 0; k < min_stance; ++k) ASSERT_FALSE(est.update(right_only).stance_switched);
  Estimate e = est.update(both);  // the left foot lands
  EXPECT_TRUE(e.stance_switched);
  EXPECT_EQ(e.stance, Leg::Left);
  EXPECT_EQ(e.step_index, 1u);
  e = est.update(both);  // the right (trailing) foot still loaded
  EXPECT_FALSE(e.stance_switched);
  EXPECT_EQ(e.stance, Leg::Left);
  SensorSample left_only = both;
  left_only.foot_contact[0] = false;
  left_only.foot_normal_force[0] = 0;
  EXPECT_FALSE(est.update(left_only).stance_switched);
  EXPECT_FALSE(est.update(both).stance_switched) << "the trailing foot bouncing back 3 ms after the impact";
  for (int k = 0; k < min_stance; ++k) ASSERT_FALSE(est.update(left_only).stance_switched);
  e = est.update(both);  // the right foot lands again after it lifted
  EXPECT_TRUE(e.stance_switched);
  EXPECT_EQ(e.stance, Leg::Right);
}
