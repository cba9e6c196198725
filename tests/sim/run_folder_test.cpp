// The run folder both wirings write (common/sim, pivot/sim/run_folder.hpp): summary.json parses
// back with every figure, the program's own members after them, outside strings escaped and
// non-finite numbers as null; steps.csv has one row per impact.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pivot/sim/run_folder.hpp"

using namespace pivot;

namespace {
std::string read(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST(RunFolder, SummaryParsesBackWithTheProgramsMembersAfterTheFigures) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("pivot_run_folder_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const RunFolder folder(dir / "nested");
  RunStatistics stats(GaitParameters{}, 0.7);
  RunOutcome run;
  run.steps = 3;
  run.sim_seconds = 1.5;
  run.fallen = true;
  run.fall_reason = "a \"quoted\" reason\nover two lines";
  const std::string text = folder.write_summary(
      stats, run, 0.5, {{"command_source", "mpc\"}, \"evil\": {"}, {"latency_us_p50", std::nan("")}, {"late_steps", {4, 9}}, {"steps", 4}});
  EXPECT_EQ(text, read(dir / "nested" / "summary.json"));
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(j["fall_reason"], run.fall_reason);
  EXPECT_EQ(j["fallen"], true);
  EXPECT_DOUBLE_EQ(j["real_time_factor"].get<double>(), 3.0);
  EXPECT_EQ(j["command_source"], "mpc\"}, \"evil\": {") << "a writer-declared name stays one string";
  EXPECT_FALSE(j.contains("evil"));
  EXPECT_TRUE(j["latency_us_p50"].is_null()) << "NaN is written as null, the file stays JSON";
  EXPECT_EQ(j["late_steps"].size(), 2u);
  EXPECT_EQ(j["steps"], 4) << "a program's member replaces the statistics' one of the same name";
  EXPECT_EQ(j.begin().key(), "steps");
  EXPECT_EQ((--j.end()).key(), "late_steps") << "the program's own members come after the figures";
  std::filesystem::remove_all(dir);
}

TEST(RunFolder, StepsCsvHasAHeaderAndOneRowPerStep) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("pivot_run_steps_" + std::to_string(::getpid()));
  const RunFolder folder(dir);
  std::vector<StepRecord> steps(2);
  steps[1].index = 2;
  steps[1].length = 0.47;
  steps[1].pivot = Eigen::Vector3d(0.8, -0.02, 0);
  folder.write_steps(steps);
  std::ifstream f(dir / "steps.csv");
  std::string header, a, b, extra;
  std::getline(f, header);
  std::getline(f, a);
  std::getline(f, b);
  EXPECT_EQ(header, "step,t,xc,yc,lx,ly,period,length,max_abs_u,pivot_x,pivot_y,pivot_z");
  EXPECT_EQ(b, "2,0,0,0,0,0,0,0.47,0,0.8,-0.02,0");
  EXPECT_FALSE(std::getline(f, extra));
  std::filesystem::remove_all(dir);
}

// Cost of transport (RunStatistics::cost_of_transport): the joints' absolute work per weight and
// horizontal distance of the COM; negative work counts as work, the unactuated joints do none.
TEST(RunFolder, CostOfTransportIsTheJointsAbsoluteWorkPerWeightAndDistance) {
  RunStatistics stats(GaitParameters{}, 0.7);
  TickRecord r;
  r.state.q = Eigen::VectorXd::Zero(8);
  r.state.qd = Eigen::VectorXd::Zero(8);
  r.state.qd(0) = 5;   // q1, unactuated: no work whatever the torque of u1
  r.state.qd(2) = 2;   // q3, driven by u1
  r.state.qd(7) = -1;  // q8, driven by u6: negative work, counted
  r.u(0) = 10;
  r.u(5) = 3;
  for (int k = 0; k <= 1000; ++k) {  // 1 s at 1 ms; the COM moves 2 m
    r.t = k * 1e-3;
    r.figure[7] = Eigen::Vector3d(2.0 * k * 1e-3, 0, 0.7);
    stats.add_tick(r);
  }
  EXPECT_TRUE(std::isnan(stats.cost_of_transport())) << "no mass set: no figure";
  EXPECT_NEAR(stats.joint_work(), (10 * 2 + 3 * 1) * 1.0, 1e-9);
  stats.set_robot(67.7, 9.81);
  EXPECT_NEAR(stats.cost_of_transport(), 23.0 / (67.7 * 9.81 * 2.0), 1e-12);
  const nlohmann::ordered_json j = stats.summary(RunOutcome{}, 1.0);
  EXPECT_NEAR(j["cost_of_transport"].get<double>(), 23.0 / (67.7 * 9.81 * 2.0), 1e-12);
}
