// The ODE plant on frictional ground (contact: frictional, common/plant/include/pivot/plant/ode_plant.hpp):
// the feet in unilateral Coulomb contact with torsional friction, against the pinned plant and
// the model. Lift-off, slip and the moment about the vertical come from the physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/plant/ground_truth.hpp"
#include "pivot/sim/run_statistics.hpp"
#include "test_support.hpp"

using namespace pivot;
using pivot::test::robot;

namespace {

PlantConfig frictional(double mu = 0.7) {
  PlantConfig c;
  c.contact = ContactModel::Frictional;
  c.friction_coefficient = mu;
  return c;
}

struct Walk {
  RunStatistics stats{GaitParameters{}, 0.7};
  unsigned steps = 0;
  bool fallen = false;
  std::string fall_reason;
  double turn = 0;  // the largest rotation of the stance frame about the vertical within one stance [rad]
};

// Walks from the `walking` initial state for `seconds` with controller `cc`; `each` sees every
// tick (pushes).
Walk walk(const PlantConfig& plant, double seconds, const ControllerConfig& cc, const std::function<void(WalkingSimulation&)>& each = {}) {
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), plant, cc);
  Walk w;
  w.stats = RunStatistics(cc.gait, plant.friction_coefficient);
  sim.on_tick = [&](const TickRecord& r) { w.stats.add_tick(r); };
  sim.reset(start.stance, start.state);
  double heading = sim.plant().frame().heading;
  while (sim.plant().time() < seconds) {
    if (each) each(sim);
    const StepEvents ev = sim.tick();
    const double h = sim.plant().frame().heading;
    if (!ev.impact) w.turn = std::max(w.turn, std::abs(std::remainder(h - heading, 2 * M_PI)));  // within a stance
    if (ev.impact) w.stats.add_impact(sim.plant(), robot()), heading = h;
    if (ev.fell) break;
  }
  w.steps = sim.plant().step_index();
  w.fallen = sim.plant().fallen();
  w.fall_reason = sim.plant().fall_reason();
  return w;
}

Walk walk(const PlantConfig& plant, double seconds, const std::function<void(WalkingSimulation&)>& each = {}) {
  return walk(plant, seconds, load_controller_config(resolve_config("controller.yaml")), each);
}

}  // namespace

TEST(FrictionalContact, TheDefaultControllerWalksOnFrictionalGroundWithAFootPatch) {
  const Walk w = walk(frictional(), 25.0);
  std::printf(
      "[ measured ] frictional, patch radius 0.1 m: %u steps in 25 s, slip %.4f m, stance foot off the ground %.3f s, "
      "min F_n %.1f N, max |F_t|/F_n %.2f, max |M_z|/F_n %.4f m, largest turn about the stance foot in one stance %.3f rad\n",
      w.steps, w.stats.slip_distance(), w.stats.stance_off_ground_seconds(), w.stats.min_normal_force(), w.stats.max_friction_ratio(),
      w.stats.max_yaw_moment_ratio(), w.turn);
  EXPECT_FALSE(w.fallen) << w.fall_reason;
  EXPECT_GE(w.steps, 50u);
  EXPECT_GT(w.stats.slip_distance(), 0) << "a real foot slides a little";
}

TEST(FrictionalContact, ASmallFootPatchCannotHoldTheTurnThePinHoldsAndTheControllerKeepsItWithinItsLimit) {
  // What the pin hides: right after each impact the paper's QP asks the ground for a moment about
  // the vertical of up to ~0.19 m x F_n. With controller.yaml's torsional_friction the QP keeps
  // it within 0.045 m x F_n, about what the 10 cm patch holds (0.047 m); a 3 cm patch holds
  // 0.014 m x F_n, less than that: the robot spins about its stance foot (measured: 0.41 rad in
  // one stance, against 0.006 rad on the 10 cm patch). Before the step adaptation it then fell;
  // with it, it walks on, turned. The pinned plant reports the moment it held.
  ControllerConfig unlimited = load_controller_config(resolve_config("controller.yaml"));
  const double limit = unlimited.torsional_friction;
  ASSERT_GT(limit, 0) << "controller.yaml sets a torsional friction";
  unlimited.torsional_friction = 0;
  const Walk pin_unlimited = walk(PlantConfig{}, 3.0, unlimited);
  const Walk pinned = walk(PlantConfig{}, 3.0);
  PlantConfig small = frictional();
  small.patch_radius = 0.03;
  const Walk spun = walk(small, 10.0);
  const Walk held = walk(frictional(), 10.0);
  std::printf(
      "[ measured ] the pin holds max |M_z|/F_n %.3f m without the QP's torsional rows, %.4f m with them (limit %.3f m); "
      "a 3 cm patch: %u steps, %s, largest turn in one stance %.3f rad (10 cm patch: %.3f rad)\n",
      pin_unlimited.stats.max_yaw_moment_ratio(), pinned.stats.max_yaw_moment_ratio(), limit, spun.steps,
      spun.fallen ? spun.fall_reason.c_str() : "no fall", spun.turn, held.turn);
  EXPECT_GT(pin_unlimited.stats.max_yaw_moment_ratio(), 0.1);
  // The rows hold at the QP ticks (200 Hz); the torque law [PA eq. 31] runs every tick between
  // them on the last QP's mu, which moves the moment a little (measured: 0.0467 m at 0.045 m).
  EXPECT_LT(pinned.stats.max_yaw_moment_ratio(), 1.05 * limit) << "the QP keeps the yaw moment within its limit";
  EXPECT_LT(held.turn, 0.02) << "the 10 cm patch holds the turn";
  EXPECT_GT(spun.turn, 0.1) << "the 3 cm patch cannot: the robot spins about its stance foot";
}

TEST(FrictionalContact, EveryFootForceStaysInTheCoulombConeAtTouchdownToo) {
  // ODE's LCP alone put the touchdown's forces outside the cone (|F_t|/F_n up to 1.37 at mu 0.7,
  // OdePlant::resolve_coulomb); the re-solve keeps both feet within mu on every tick, impacts
  // and double support included, and the touchdown still slides (a foot on the cone).
  const PlantConfig plant = frictional(0.7);
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), plant, load_controller_config(resolve_config("controller.yaml")));
  sim.reset(start.stance, start.state);
  double worst = 0;
  unsigned on_cone = 0, ticks = 0;
  while (sim.plant().step_index() < 10 && !sim.plant().fallen()) {
    sim.tick();
    ++ticks;
    for (const FootContact& f : sim.plant().feet()) {
      if (!f.contact || f.force.z() < 1.0) continue;
      const double ratio = std::hypot(f.force.x(), f.force.y()) / f.force.z();
      worst = std::max(worst, ratio);
      if (ratio > 0.7 * (1 - 1e-3)) ++on_cone;
    }
  }
  const Plant::CoulombCounts c = sim.plant().coulomb_counts();
  std::printf(
      "[ measured ] 10 steps, %u ticks: max |F_t|/F_n %.6f (mu 0.7), %u foot-ticks on the cone, %llu ticks re-solved, %llu unresolved\n",
      ticks, worst, on_cone, static_cast<unsigned long long>(c.resolved), static_cast<unsigned long long>(c.unresolved));
  ASSERT_FALSE(sim.plant().fallen()) << sim.plant().fall_reason();
  EXPECT_LE(worst, 0.7 * (1 + kCoulombTolerance));
  EXPECT_GT(c.resolved, 0u) << "the touchdowns need the re-solve";
  EXPECT_EQ(c.unresolved, 0u);
  EXPECT_GT(on_cone, 10u) << "the feet slide at touchdown";
}

TEST(FrictionalContact, ASlidingFootsFrictionOpposesItsSlipOnTheCone) {
  // Coulomb: a foot that slides is resisted by mu F_n against the slip of its contact point. ODE's
  // pyramid put it on a corner (both tangents at mu F_n): measured 37 degrees off the slip with
  // |F_t|/F_n 0.63 at mu 0.7, on a pushed robot's foot that then slid on at 2.4 m/s
  // (OdePlant::resolve_coulomb). On mu 0.2 the feet slide through much of every stance.
  const PlantConfig plant = frictional(0.2);
  const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), plant, cc);
  sim.reset(start.stance, start.state);
  unsigned sliding = 0;
  double worst_angle = 0, worst_ratio_error = 0;
  for (int k = 0; k < 1500 && !sim.plant().fallen(); ++k) {
    const RobotBodies before = sim.plant().bodies();
    sim.tick();
    const RobotBodies after = sim.plant().bodies();
    const std::array<FootContact, 2> feet = sim.plant().feet();
    for (int leg = 0; leg < 2; ++leg) {
      const FootContact& f = feet[leg];
      if (!f.contact || f.normal_force() < 1.0) continue;
      // The contact point's velocity in the ground plane, at the tick's start and end.
      const auto slip = [&](const RobotBodies& b) {
        const Eigen::Vector3d at = foot_position(robot(), b, leg == 0 ? Leg::Right : Leg::Left) - plant.foot_radius * f.normal;
        const BodyState& t = b[leg == 0 ? kPhysRightTibia : kPhysLeftTibia];
        const Eigen::Vector3d v = t.v + t.w.cross(at - t.p);
        return Eigen::Vector3d(v - v.dot(f.normal) * f.normal);
      };
      const Eigen::Vector3d s0 = slip(before), s1 = slip(after);
      // Sliding through the whole tick along the slip it started with (friction opposes the slip at
      // the tick's start; a foot it stops along that direction is held inside the cone).
      if (s0.norm() < 0.05 || s1.dot(s0.normalized()) < 0.05) continue;
      ++sliding;
      const Eigen::Vector3d ft = f.force - f.normal_force() * f.normal;
      const double angle = std::acos(std::clamp(-ft.dot(s0) / (ft.norm() * s0.norm()), -1.0, 1.0));
      worst_angle = std::max(worst_angle, angle);
      worst_ratio_error = std::max(worst_ratio_error, std::abs(ft.norm() / f.normal_force() - 0.2));
    }
  }
  std::printf("[ measured ] mu 0.2, 1.5 s: %u sliding foot-ticks; friction at most %.3f deg off the slip, |F_t|/F_n within %.2e of mu\n",
              sliding, worst_angle * 180 / M_PI, worst_ratio_error);
  EXPECT_GT(sliding, 50u) << "the feet slide on mu 0.2";
  EXPECT_LT(worst_angle * 180 / M_PI, 1.0) << "the friction opposes the slip";
  EXPECT_LT(worst_ratio_error, 0.2 * kCoulombTolerance) << "and sits on the cone";
}

TEST(FrictionalContact, OnLowFrictionTheStanceFootSlipsAndTheRecordShowsIt) {
  // The record's slip is the contact point's (a sphere foot's centre also moves as it rolls). A
  // bound of 0.1 m on mu 0.2 was dropped on 2026-12-25: it was measured (0.28 m) on the plant whose
  // re-solve left a sliding foot free across its misdirected friction (ASlidingFoots... above).
  unsigned sliding[2] = {0, 0};  // foot-ticks in contact with the contact point faster than 5 cm/s
  const auto count = [&](int i) {
    return [&sliding, i](WalkingSimulation& sim) {
      for (const FootContact& f : sim.plant().feet())
        if (f.contact && f.velocity.head<2>().norm() > 0.05) ++sliding[i];
    };
  };
  const Walk grip = walk(frictional(0.7), 1.0, count(0)), ice = walk(frictional(0.2), 1.0, count(1));
  std::printf("[ measured ] the first second: slip mu 0.7 %.4f m, mu 0.2 %.4f m; sliding foot-ticks %u, %u\n", grip.stats.slip_distance(),
              ice.stats.slip_distance(), sliding[0], sliding[1]);
  EXPECT_GT(ice.stats.slip_distance(), 3 * grip.stats.slip_distance());
  EXPECT_GT(sliding[1], 3 * sliding[0]);
}

TEST(FrictionalContact, AnUpwardPushLiftsTheStanceFootOffTheGroundAndTheSensorsSayIt) {
  const PlantConfig plant = frictional();
  const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), plant, cc);
  sim.reset(start.stance, start.state);
  for (int k = 0; k < 200; ++k) sim.tick();  // mid-stance
  const int st = sim.plant().frame().stance == Leg::Right ? 0 : 1;
  ASSERT_TRUE(sim.plant().feet()[st].contact);
  // More than the robot's weight, for 0.1 s: the controller extends the stance leg to keep the
  // foot down (the QP keeps f_z >= fz_min) until the leg can follow no more (measured: 76 ms).
  sim.plant().push(kPhysTorso, Eigen::Vector3d(0, 0, 2500), 0.1);
  bool lifted = false, sensed = false;
  int k = 0;
  for (; k < 100 && !lifted; ++k) {
    sim.tick();
    lifted = !sim.plant().feet()[st].contact;
    sensed = !sim.plant().sensors().foot_contact[st] && sim.plant().sensors().foot_normal_force[st] == 0;
    const GroundTruthSample g = ground_truth(sim.plant(), 0, 0);
    EXPECT_EQ(g.contact_model, "frictional");
    EXPECT_EQ(g.feet[st].contact, sim.plant().feet()[st].contact);
  }
  std::printf("[ measured ] 2500 N up on the torso: the stance foot left the ground after %d ms\n", k);
  EXPECT_TRUE(lifted) << "the stance foot left the ground";
  EXPECT_TRUE(sensed) << "SensorState reports it";
}

TEST(FrictionalContact, ThePinsMomentAboutTheVerticalIsTheModelsBlockedAxisMoment) {
  // The pinned ODE plant's measured moment about the vertical against the model's m_n along the
  // blocked axis n ([PA eq. 1], outputs.hpp), projected on the vertical: n_z = cos q1.
  const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
  const auto start = load_initial_states(resolve_config("initial_states.yaml"), robot()).at("walking");
  WalkingSimulation sim(robot(), PlantConfig{}, cc);
  sim.reset(start.stance, start.state);
  double worst = 0, largest = 0;
  for (int k = 0; k < 400; ++k) {
    const StepEvents ev = sim.tick();
    if (ev.impact) break;
    const TickRecord& r = sim.last();
    const OutputDynamics& o = r.control.outputs;
    const double predicted = ((o.Mn_u * r.u)(0) + o.mn_0) * o.blocked_axis.z();  // canonical (right-stance) frame
    const double sigma = r.stance == Leg::Right ? 1.0 : -1.0;                    // a pseudo-vector's z in the mirrored frame
    const double measured = sigma * sim.plant().feet()[r.stance == Leg::Right ? 0 : 1].yaw_moment;
    if (k < 5) continue;  // the pin's ERP settles the placed state
    worst = std::max(worst, std::abs(measured - predicted));
    largest = std::max(largest, std::abs(predicted));
  }
  std::printf("[ measured ] pin moment about the vertical: ODE vs model max difference %.2f N m (largest %.1f N m)\n", worst, largest);
  EXPECT_GT(largest, 20.0);
  EXPECT_LT(worst, 0.05 * largest);
}
