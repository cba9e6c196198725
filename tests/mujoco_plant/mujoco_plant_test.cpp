// The MuJoCo plant's pieces (services/mujoco_plant): the driver's rules of docs/hardware.md case
// by case, and the MuJoCo model against Pivot's own kinematics and momentum (two engines, one
// convention: the encoder angles of a keyframe put MuJoCo's links where the model puts them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "command_gate.hpp"
#include "mujoco_biped.hpp"
#include "push_request.hpp"
#include "stance_tracker.hpp"
#include "pivot/plant/model_plant.hpp"
#include "pivot/plant/ode_plant.hpp"
#include "pivot/terrain/terrain_loader.hpp"
#include "test_support.hpp"

using namespace pivot;
using namespace pivot::mujoco;

namespace {

pivot_msg_JointCommand torque_command(std::uint64_t sensor_seq, double u) {
  pivot_msg_JointCommand c{};
  c.sensor_seq = sensor_seq;
  c.mode = pivot_msg_MODE_TORQUE;
  for (double& t : c.torque) t = u;
  std::snprintf(c.sender, sizeof c.sender, "mpc");
  return c;
}
const Torques kStill{};

}  // namespace

TEST(MujocoCommandGate, AppliesTheNewestCommandAndClampsToTheLimit) {
  CommandGate g{GateConfig{}};
  ASSERT_TRUE(g.offer(torque_command(4, 10)));
  EXPECT_EQ(g.decide(4, kStill).torque[0], 10);
  EXPECT_EQ(g.decide(4, kStill).source, TickSource::Command);
  EXPECT_FALSE(g.offer(torque_command(3, 20))) << "older than the newest";
  EXPECT_EQ(g.counters().superseded, 1u);
  ASSERT_TRUE(g.offer(torque_command(5, 300)));
  EXPECT_EQ(g.decide(5, kStill).torque[2], 250);
  EXPECT_EQ(g.counters().clamped, 1u);
}

TEST(MujocoCommandGate, RejectsGarbageAndKeepsThePreviousCommand) {
  CommandGate g{GateConfig{}};
  ASSERT_TRUE(g.offer(torque_command(1, 5)));
  pivot_msg_JointCommand nan = torque_command(2, 5);
  nan.torque[3] = std::nan("");
  EXPECT_FALSE(g.offer(nan));
  EXPECT_FALSE(g.offer(torque_command(2, 1001))) << "beyond 4 x the limit";
  pivot_msg_JointCommand mode = torque_command(2, 5);
  mode.mode = static_cast<pivot_msg_CommandMode>(7);
  EXPECT_FALSE(g.offer(mode));
  pivot_msg_JointCommand gain = torque_command(2, 5);
  gain.mode = pivot_msg_MODE_DAMPING;
  gain.damping_gain = 500;
  EXPECT_FALSE(g.offer(gain));
  EXPECT_EQ(g.counters().rejected, 4u);
  EXPECT_NE(g.last_error().find("rejected"), std::string::npos);
  EXPECT_EQ(g.decide(2, kStill).torque[0], 5) << "the previous command holds";
}

TEST(MujocoCommandGate, DampsWhenTheNewestCommandAnswersASampleOlderThanTheTimeout) {
  CommandGate g{GateConfig{}};
  const Torques qd{1, 0, 0, 0, 0, -2};
  EXPECT_TRUE(g.decide(0, qd).fallback) << "no command yet";
  ASSERT_TRUE(g.offer(torque_command(10, 7)));
  EXPECT_EQ(g.decide(30, qd).source, TickSource::Command) << "20 samples old: held";
  const TickTorques t = g.decide(31, qd);
  EXPECT_TRUE(t.fallback);
  EXPECT_DOUBLE_EQ(t.torque[0], -10);
  EXPECT_DOUBLE_EQ(t.torque[5], 20);
  EXPECT_EQ(g.counters().fallback_ticks, 2u);
}

TEST(MujocoCommandGate, ACommandFromBeforeTheImpactDrivesOnlyThroughItsAnticipatedAnswer) {
  CommandGate g{GateConfig{}};
  pivot_msg_JointCommand c = torque_command(97, 40);
  c.has_impact_torque = true;
  for (double& u : c.impact_torque) u = -60;
  ASSERT_TRUE(g.offer(c));
  g.new_stance(100);
  EXPECT_FALSE(g.answers_current_stance());
  for (std::uint64_t due = 100; due < 110; ++due) {
    const TickTorques t = g.decide(due, kStill);
    EXPECT_EQ(t.source, TickSource::ImpactAnswer);
    EXPECT_EQ(t.torque[1], -60) << "never the previous stance's torque";
  }
  EXPECT_TRUE(g.decide(110, kStill).fallback) << "10 ticks at most";
  ASSERT_TRUE(g.offer(torque_command(100, 3)));
  EXPECT_TRUE(g.answers_current_stance());
  EXPECT_EQ(g.decide(110, kStill).torque[0], 3);

  CommandGate early{GateConfig{}};
  pivot_msg_JointCommand old = c;
  old.sensor_seq = 94;  // 6 samples before the impact: beyond the 5
  ASSERT_TRUE(early.offer(old));
  early.new_stance(100);
  EXPECT_TRUE(early.decide(100, kStill).fallback);
  CommandGate plain{GateConfig{}};
  ASSERT_TRUE(plain.offer(torque_command(99, 40)));
  plain.new_stance(100);
  EXPECT_TRUE(plain.decide(100, kStill).fallback) << "no anticipated answer: damp, never the old torque";
}

TEST(MujocoCommandGate, TheEStopLatchesDampingWhateverArrivesAndSurvivesAClear) {
  CommandGate g{GateConfig{}};
  g.set_estop(true);
  ASSERT_TRUE(g.offer(torque_command(1, 50)));
  EXPECT_EQ(g.decide(1, Torques{2, 0, 0, 0, 0, 0}).source, TickSource::EStop);
  EXPECT_DOUBLE_EQ(g.decide(1, Torques{2, 0, 0, 0, 0, 0}).torque[0], -20);
  g.clear();
  EXPECT_TRUE(g.estopped());
  g.set_estop(false);
  ASSERT_TRUE(g.offer(torque_command(2, 50)));
  EXPECT_EQ(g.decide(2, kStill).torque[0], 50);
}

TEST(MujocoStanceTracker, SwitchesOnlyAfterTheSwingFootLeftTheGroundAndLoadsAboveTheThresholdPastTheMinimumStance) {
  StanceTracker s(30, 50);
  s.reset(0);
  bool both[2] = {true, true}, stance_only[2] = {true, false};
  double loaded[2] = {600, 100}, light[2] = {600, 20};
  EXPECT_FALSE(s.update(both, loaded)) << "the trailing foot still loaded after a reset: not an impact";
  EXPECT_FALSE(s.update(stance_only, loaded));
  EXPECT_FALSE(s.update(both, loaded)) << "back within the first 50 samples of the stance: a bounce";
  for (int k = 0; k < 50; ++k) ASSERT_FALSE(s.update(stance_only, loaded));
  EXPECT_FALSE(s.update(both, light)) << "below the touchdown force";
  EXPECT_TRUE(s.update(both, loaded));
  EXPECT_EQ(s.stance(), 1);
  EXPECT_EQ(s.step_index(), 1u);
  double swapped[2] = {100, 600};
  for (int k = 0; k < 60; ++k) EXPECT_FALSE(s.update(both, swapped)) << "the old stance foot has not left the ground yet";
}

TEST(MujocoPushRequest, RefusesPushesBeyondTheLimits) {
  pivot_msg_SimControl c{};
  c.command = pivot_msg_SIM_PUSH;
  c.push_force = {100, 0, 0};
  c.push_duration = 0.1;
  EXPECT_EQ(push_refusal(c, PushLimits{}), "");
  c.push_duration = 3;  // 300 N s
  EXPECT_NE(push_refusal(c, PushLimits{}).find("impulse"), std::string::npos);
  c.push_force = {std::nan(""), 0, 0};
  EXPECT_NE(push_refusal(c, PushLimits{}), "");
  c.push_force = {6000, 0, 0};
  c.push_duration = 0.01;
  EXPECT_NE(push_refusal(c, PushLimits{}).find("force"), std::string::npos);
}

// The MJCF the build generated (deploy/pivot mjcf): MuJoCo's forward kinematics of a keyframe's
// encoder angles against Pivot's, and MuJoCo's momentum about the pivot against the state's
// post-impact targets (initial_states.yaml).
TEST(MujocoBiped, AKeyframePutsTheLinksWhereThePivotModelPutsThem) {
  MujocoBiped b(PIVOT_MJCF);
  const BipedModel& model = test::robot();
  const InitialStates states = load_initial_states(resolve_config("initial_states.yaml"), model);
  const PlantConfig physics = load_plant_config(YamlReader::from_file(resolve_config("plant.yaml")).child("physics"));
  for (const char* name : {"walking", "walking_left", "crouched"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(b.reset(name));
    const InitialState& s = states.at(name);
    StanceFrame frame;
    frame.stance = s.stance;
    frame.origin = Eigen::Vector3d(0, 0, physics.foot_radius);
    const RobotBodies bodies = bodies_from_state(model, frame, s.state.q, s.state.qd);
    pivot_msg_GroundTruth g{};
    b.truth(g, s.stance == Leg::Right ? 0 : 1);
    for (int l = 0; l < kNumLinks; ++l) {
      const auto& p = g.links[l].position;
      EXPECT_LT((Eigen::Vector3d(p.x, p.y, p.z) - bodies[l].p).norm(), 1e-9) << physical_link_name(l);
      const auto& o = g.links[l].orientation;
      const Eigen::Matrix3d R = Eigen::Quaterniond(o.w, o.x, o.y, o.z).toRotationMatrix();
      EXPECT_LT((R - bodies[l].R).norm(), 1e-9) << physical_link_name(l);
    }
    const double m = model.params().total_mass();
    const Eigen::Vector3d L = model.angular_momentum<double>(s.state.q, s.state.qd);
    EXPECT_NEAR(g.angular_momentum.x, L.x(), 1e-6 * m);
    EXPECT_NEAR(g.angular_momentum.y, L.y(), 1e-6 * m);
    EXPECT_NEAR(g.angular_momentum.z, L.z(), 1e-6 * m);
    std::printf("[ measured ] %s: MuJoCo L/m about the pivot (%.4f, %.4f, %.4f), the model's (%.4f, %.4f, %.4f)\n", name,
                g.angular_momentum.x / m, g.angular_momentum.y / m, g.angular_momentum.z / m, L.x() / m, L.y() / m, L.z() / m);
  }
}

TEST(MujocoBiped, StandingOnBothFeetTheGroundCarriesTheWeightAndTheAccelerometerReadsGravity) {
  MujocoBiped b(PIVOT_MJCF);
  ASSERT_TRUE(b.reset("upright"));
  for (int i = 0; i < 50; ++i) b.step(Torques{}, 0.001);  // straight legs: the knees cannot bend forward on their own in 50 ms
  const double weight = test::robot().params().total_mass() * test::robot().params().gravity;
  const double fz = b.foot(0).force[2] + b.foot(1).force[2];
  EXPECT_NEAR(fz, weight, 0.02 * weight);
  EXPECT_TRUE(b.foot(0).contact && b.foot(1).contact);
  pivot_msg_SensorState s{};
  b.sense(s);
  EXPECT_NEAR(s.imu_linear_acceleration.z, test::robot().params().gravity, 0.3);
  EXPECT_NEAR(s.imu_orientation.w, 1.0, 1e-3);
  std::printf("[ measured ] upright after 50 ms: feet carry %.1f N of %.1f N, accelerometer z %.3f m/s^2\n", fz, weight,
              s.imu_linear_acceleration.z);
}

// Two engines, the same robot, the same ground parameters, the same torques: from the walking
// keyframe, open loop, MuJoCo against the ODE plant's frictional contact, and both against the
// rigid pin (the paper's model and the ODE pin, which agree with each other).
TEST(MujocoBiped, UnderTheSameTorquesMujocoAndTheOdePlantAgree) {
  MujocoBiped b(PIVOT_MJCF);
  ASSERT_TRUE(b.reset("walking"));
  PlantConfig physics = load_plant_config(YamlReader::from_file(resolve_config("plant.yaml")).child("physics"));
  physics.contact = ContactModel::Frictional;
  const InitialStates states = load_initial_states(resolve_config("initial_states.yaml"), test::robot());
  const CanonicalState& x0 = states.at("walking").state;
  OdePlant ode(test::robot(), physics);
  const StanceFrame frame;
  ode.reset(frame, x0.q, x0.qd);
  PlantConfig pinned = physics;
  pinned.contact = ContactModel::Pinned;
  ModelPlant rigid(test::robot(), pinned);
  rigid.reset(frame, x0.q, x0.qd);
  OdePlant ode_pinned(test::robot(), pinned);
  ode_pinned.reset(frame, x0.q, x0.qd);
  const Torques u{-207, 250, -250, 7, -190, -38};  // the controller's first command from this state
  JointVector uj;
  for (int i = 0; i < 6; ++i) uj(i) = u[i];
  double torso_apart = 0, force_apart = 0, rate_mujoco = 0, rate_ode = 0, rate_pins = 0;
  for (int k = 1; k <= 40; ++k) {
    b.step(u, 0.001);
    ode.step(uj);
    rigid.step(uj);
    ode_pinned.step(uj);
    pivot_msg_GroundTruth g{};
    b.truth(g, 0);
    pivot_msg_SensorState s{};
    b.sense(s);
    const RobotBodies ob = ode.bodies();
    const Eigen::Vector3d mt(g.links[0].position.x, g.links[0].position.y, g.links[0].position.z);
    torso_apart = std::max(torso_apart, (mt - ob[kPhysTorso].p).norm());
    if (k >= 5) force_apart = std::max(force_apart, std::abs(b.foot(0).force[2] - ode.feet()[0].force.z()) / ode.feet()[0].force.z());
    // The stance leg's joints (the swing foot starts on the ground, which the pins do not have).
    JointVector qd_mujoco;
    for (int j = 0; j < 6; ++j) qd_mujoco(j) = s.joint_velocity[j];
    const JointVector qd_rigid = joint_readings(rigid.bodies()).velocity;
    rate_mujoco = std::max(rate_mujoco, (qd_mujoco - qd_rigid).head(3).cwiseAbs().maxCoeff());
    rate_ode = std::max(rate_ode, (joint_readings(ob).velocity - qd_rigid).head(3).cwiseAbs().maxCoeff());
    rate_pins = std::max(rate_pins, (joint_readings(ode_pinned.bodies()).velocity - qd_rigid).head(3).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(torso_apart, 1e-3) << "[m] over 40 ms";
  EXPECT_LT(force_apart, 0.05) << "normal force, from 5 ms on";
  EXPECT_LT(rate_pins, 0.02) << "the two pins";
  EXPECT_LT(rate_mujoco, rate_ode) << "MuJoCo's ground is the stiffer one: nearer the rigid pin";
  std::printf(
      "[ measured ] same torques for 40 ms: torso %.2f mm apart, normal force %.1f %% apart; stance-leg joint rates off the rigid pin: "
      "MuJoCo %.3f, ODE frictional %.3f, ODE pinned %.4f rad/s\n",
      torso_apart * 1e3, force_apart * 100, rate_mujoco, rate_ode, rate_pins);
}

// The terrain in the MJCF (pivot mjcf --terrain, docs/terrain.md): MuJoCo's height field and the
// friction patches' boxes put the ground where terrain.yaml does, the walk starts on it, and the
// torso's height is measured from the ground beneath it.
TEST(MujocoBiped, TheTerrainOfTheMjcfIsWhereTheTerrainFilePutsIt) {
  const std::string dir = ::testing::TempDir() + "pivot_mjcf_terrain";
  std::filesystem::create_directories(dir);
  const std::string terrain = dir + "/terrain.yaml", mjcf = dir + "/model.xml";
  {
    std::ofstream f(terrain);
    f << "extent: {x: [-2, 12], y: [-1.5, 2]}\nfeatures:\n  - slope: {from_x: 6, angle_deg: 10}\n  - step: {x: 2, height: 0.05}\n"
         "  - step: {x: 4, height: -0.08}\n  - rough: {from_x: 9, to_x: 11, amplitude: 0.02, wavelength: 0.4, seed: 2}\n"
         "  - friction: {from_x: 0.5, to_x: 1.5, mu: 0.3}\n";
  }
  ASSERT_EQ(std::system((std::string(PIVOT_MJCF_BIN) + " -o " + mjcf + " --terrain " + terrain + " 2>/dev/null").c_str()), 0);
  const Terrain t = load_terrain_file(terrain);
  MujocoBiped b(mjcf);
  ASSERT_TRUE(b.reset("walking"));
  b.step(Torques{}, 0.001);
  EXPECT_TRUE(b.foot(0).contact || b.foot(1).contact) << "the walk starts on the ground";
  EXPECT_NEAR(b.torso_height(), 0.7 + 0.25, 0.3) << "the torso's COM above the ground beneath it, not above z = 0";
  char error[1000] = "";
  mjModel* m = mj_loadXML(mjcf.c_str(), nullptr, error, sizeof error);
  ASSERT_TRUE(m) << error;
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  const mjtByte ground[mjNGROUP] = {0, 0, 1, 0, 0, 0};
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const double x = -1.9 + 13.8 * ((k * 37) % 300) / 300.0, y = -1.4 + 3.3 * ((k * 53) % 300) / 300.0;
    bool near_edge = false;
    for (const TerrainStep& s : t.steps) near_edge |= std::abs(x - s.x) < 0.03;
    if (near_edge) continue;  // a step's edge is one sample wide
    const mjtNum from[3] = {x, y, 5.0}, down[3] = {0, 0, -1};
    int geom = -1;
    const mjtNum dist = mj_ray(m, d, from, down, ground, 1, -1, &geom);
    ASSERT_GE(dist, 0) << "no ground at " << x << ", " << y;
    const bool patch = x >= 0.5 && x <= 1.5;
    EXPECT_NEAR(5.0 - dist, t.height(x, y) + (patch ? 0.001 : 0.0), 2e-4) << x << ", " << y;
    EXPECT_EQ(std::string(mj_id2name(m, mjOBJ_GEOM, geom)), patch ? "ground_patch_0" : "ground");
    ++checked;
  }
  EXPECT_GT(checked, 250);
  const int patch = mj_name2id(m, mjOBJ_GEOM, "ground_patch_0");
  ASSERT_GE(patch, 0);
  EXPECT_NEAR(m->geom_friction[3 * patch], 0.3, 1e-12);
  EXPECT_EQ(m->geom_priority[patch], 1) << "a contact takes the ground's friction, not the larger of the two";
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(MujocoBiped, APerturbedStartChangesTheJointVelocitiesAndKeepsTheStanceFootAsItWas) {
  MujocoBiped b(PIVOT_MJCF);
  ASSERT_TRUE(b.reset("walking"));
  const std::array<double, 6> keyframe = b.joint_velocity();
  const FootReading stance_before = b.foot(0);  // 'walking' stands on the right foot
  b.perturb_joint_velocities(7, 0.1, 0);
  const std::array<double, 6> perturbed = b.joint_velocity();
  int changed = 0;
  for (int j = 0; j < 6; ++j) {
    EXPECT_LE(std::abs(perturbed[j] - keyframe[j]), 0.1 * std::abs(keyframe[j]) + 1e-12) << j;
    changed += std::abs(perturbed[j] - keyframe[j]) > 1e-3 * std::abs(keyframe[j]);
  }
  EXPECT_GE(changed, 5) << "every joint's velocity drawn anew";
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(b.foot(0).velocity[a], stance_before.velocity[a], 1e-9) << "the torso took up the change: the stance foot moves as before";
    EXPECT_NEAR(b.foot(0).point[a], stance_before.point[a], 1e-12);
  }
  ASSERT_TRUE(b.reset("walking"));
  b.perturb_joint_velocities(7, 0.1, 0);
  EXPECT_EQ(b.joint_velocity(), perturbed) << "one seed, one start";
}

// GroundTruth's foot velocity in contact is the velocity of the foot's own point at the contact
// (docs/hardware.md): the stance foot of the walking keyframe rolls on the ground as the robot
// falls forward unactuated, its sphere's centre moving with it, and its contact point stays put.
TEST(MujocoBiped, AStanceFootRollingOnTheGroundReportsNoSlip) {
  MujocoBiped b(PIVOT_MJCF);
  ASSERT_TRUE(b.reset("walking"));  // on the right foot
  const double dt = 0.001;
  double centre = 0, contact = 0;
  int n = 0;
  for (int i = 0; i < 60; ++i) {
    const FootReading before = b.foot(0);  // a copy: the point before this tick
    ASSERT_TRUE(b.step(kStill, dt));
    const FootReading& f = b.foot(0);
    // The first 10 ms: the contact settling. The keyframe's foot is lightly loaded (~90 N), and
    // MuJoCo's soft contact lets it off the ground for single ticks: those are left out.
    if (!f.contact || i < 10) continue;
    centre += std::hypot(f.point[0] - before.point[0], f.point[1] - before.point[1]) / dt;
    contact += std::hypot(f.velocity[0], f.velocity[1]);
    ++n;
  }
  ASSERT_GE(n, 25) << "the stance foot stayed on the ground for most of the 50 ms";
  centre /= n;
  contact /= n;
  std::printf("[ measured ] rolling stance foot over %d ms: sphere centre %.4f m/s, contact point %.5f m/s\n", n, centre, contact);
  EXPECT_GT(centre, 0.01) << "the foot rolls: its centre moves";
  EXPECT_LT(contact, 0.1 * centre) << "the contact point does not slide";
}
