// DDS Security, as a user sees it (docs/security.md). A lockstep stack whose services each run
// with their own identity (deploy/launch/topics.yaml), on domains 193-196 and 198:
//   * a participant without security (another process) sees none of its data, and its
//     JointCommand writer, of any ownership strength, never reaches the plant;
//   * the read-only `tap` identity can read but not create a JointCommand writer;
//   * a certificate of another CA, expired permissions and altered permissions are refused,
//     and `pivot keys check` says which;
//   * on the wire (Cyclone's packet capture) the secured stack carries none of a known
//     plaintext that the unsecured one carries.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "GroundTruth.h"
#include "JointCommand.h"
#include "SensorState.h"
#include "ServiceStatus.h"
#include "pivot/dds/authority.hpp"
#include "pivot/dds/dds.hpp"
#include "process.hpp"
#include "rogue_writer.hpp"

using namespace pivot;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

using Env = std::vector<std::pair<std::string, std::string>>;

const fs::path& work_dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / "pivot_security_test";
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::string keys_cmd(const std::string& args) { return "/usr/bin/python3 " PIVOT_DEPLOY_DIR "/tools/pivot_keys.py " + args; }

// Runs a command; its exit code and combined output.
std::pair<int, std::string> run(const std::string& cmd) {
  const std::string out = (work_dir() / "cmd.out").string();
  const int rc = std::system((cmd + " >" + out + " 2>&1").c_str());
  std::ifstream f(out);
  return {WEXITSTATUS(rc), std::string(std::istreambuf_iterator<char>(f), {})};
}

constexpr const char* kCanary = "mpc-canary-7f3a91c2";  // tests/config/mpc_canary.yaml's service name

// A keystore of the topic graph in work_dir()/NAME (`init_args`: e.g. --no-origin-auth), with
// the canary MPC's identity added.
std::string make_keystore(const std::string& name, const std::string& init_args = "") {
  const std::string d = (work_dir() / name).string();
  const auto [rc, out] = run(keys_cmd("init --force --dir " + d + " " + init_args));
  EXPECT_EQ(rc, 0) << out;
  // The canary MPC (tests/config/mpc_canary.yaml) heartbeats under its own name, which only
  // an identity granted ServiceStatus in that partition may do.
  const auto [rc2, out2] =
      run(keys_cmd("add " + std::string(kCanary) + " --dir " + d + " --publish JointCommand@primary MpcDiagnostics ServiceStatus@" +
                   kCanary + " --subscribe RobotState GaitReference"));
  EXPECT_EQ(rc2, 0) << out2;
  return d;
}

const std::string& keystore() {
  static const std::string k = make_keystore("keys");
  return k;
}

Env as(const std::string& identity, const std::string& keys = keystore()) {
  if (identity.empty()) return {{"PIVOT_IDENTITY", ""}};
  return {{"PIVOT_KEYS", keys}, {"PIVOT_IDENTITY", identity}};
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// A participant of this process with `identity` ("" unsecured).
std::unique_ptr<dds::Participant> participant(int domain, const std::string& identity, const std::string& keys = keystore()) {
  if (identity.empty()) {
    unsetenv("PIVOT_IDENTITY");
  } else {
    setenv("PIVOT_KEYS", keys.c_str(), 1);
    setenv("PIVOT_IDENTITY", identity.c_str(), 1);
  }
  auto p = std::make_unique<dds::Participant>(domain);
  unsetenv("PIVOT_IDENTITY");
  return p;
}

// The four stack services in lockstep; `capture`: Cyclone's packet capture of the plant.
struct Stack {
  // `standby_estimator`: also lane b's estimator (RobotState_b), what a standby lane's MPC reads.
  // `keys`: the keystore of a secured stack (default: keystore()).
  Stack(int domain, bool secure, const std::string& capture = "", bool standby_estimator = false, const std::string& keys = "") {
    const std::string d = std::to_string(domain);
    auto env = [&](const std::string& name) {
      Env e = as(secure ? name : "", keys.empty() ? keystore() : keys);
      if (!capture.empty() && name == "plant")
        e.emplace_back("CYCLONEDDS_URI", "file://" PIVOT_DEPLOY_DIR "/dds/loopback.xml,<Tracing><PacketCaptureFile>" + capture +
                                             "</PacketCaptureFile></Tracing>");
      return e;
    };
    const std::string tag = "d" + d + "_";
    est = std::make_unique<test::ChildProcess>(std::vector<std::string>{PIVOT_BIN_DIR "/pivot_estimator", "--domain", d},
                                               (work_dir() / (tag + "estimator.log")).string(), env("estimator"));
    planner = std::make_unique<test::ChildProcess>(std::vector<std::string>{PIVOT_BIN_DIR "/pivot_planner", "--domain", d},
                                                   (work_dir() / (tag + "planner.log")).string(), env("planner"));
    mpc = std::make_unique<test::ChildProcess>(
        std::vector<std::string>{PIVOT_BIN_DIR "/pivot_mpc", "--domain", d, "--config", PIVOT_TEST_CONFIG_DIR "/mpc_canary.yaml"},
        (work_dir() / (tag + "mpc.log")).string(), env(kCanary));
    if (standby_estimator) {
      Env e = env("estimator-b");
      e.emplace_back("PIVOT_LANE", "b");
      est_b = std::make_unique<test::ChildProcess>(std::vector<std::string>{PIVOT_BIN_DIR "/pivot_estimator", "--domain", d},
                                                   (work_dir() / (tag + "estimator-b.log")).string(), e);
    }
    std::this_thread::sleep_for(500ms);
    plant =
        std::make_unique<test::ChildProcess>(std::vector<std::string>{PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "lockstep"},
                                             (work_dir() / (tag + "plant.log")).string(), env("plant"));
  }
  void stop() {
    EXPECT_EQ(plant->stop(), 0) << plant->log();
    EXPECT_EQ(mpc->stop(), 0) << mpc->log();
    EXPECT_EQ(planner->stop(), 0);
    EXPECT_EQ(est->stop(), 0);
    if (est_b) {
      EXPECT_EQ(est_b->stop(), 0);
    }
  }
  std::unique_ptr<test::ChildProcess> est, est_b, planner, mpc, plant;
};

// A secured monitor's view of the stack: GroundTruth ticks (steps, falls, ticks that applied the
// rogue's torque) and the plant's heartbeat.
struct Observation {
  std::uint64_t ticks = 0, rogue = 0;
  unsigned first_step = 0, last_step = 0;
  bool fallen = false;
};
struct Monitor {
  explicit Monitor(int domain)
      : p(participant(domain, "monitor")),
        tt(*p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream()),
        tst(*p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status()),
        truth(*p, tt, dds::qos::stream_history(4096)),
        status(*p, tst, dds::qos::partitioned(dds::qos::stream_history(256), {"*"})) {}
  Observation watch(std::chrono::seconds how_long) {
    Observation o;
    const auto end = std::chrono::steady_clock::now() + how_long;
    while (std::chrono::steady_clock::now() < end) {
      truth.wait(50ms);
      while (auto g = truth.take()) {
        if (!o.ticks++) o.first_step = g->step_index;
        o.last_step = g->step_index;
        o.rogue += test::rogue_applied(g->applied_torque);
        o.fallen = o.fallen || g->fallen;
      }
    }
    return o;
  }
  // The plant's newest heartbeat once `done` holds for it (or the last one after `timeout`).
  std::optional<pivot_msg_ServiceStatus> plant(std::chrono::seconds timeout,
                                               const std::function<bool(const pivot_msg_ServiceStatus&)>& done) {
    std::optional<pivot_msg_ServiceStatus> ps;
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      status.wait(50ms);
      while (auto s = status.take())
        if (std::string(s->name) == "plant") ps = *s;
      if (ps && done(*ps)) break;
    }
    return ps;
  }
  std::unique_ptr<dds::Participant> p;
  dds::Topic tt, tst;
  dds::Reader<pivot_msg_GroundTruth> truth;
  dds::Reader<pivot_msg_ServiceStatus> status;
};

}  // namespace

// The outsider, in its own process (Cyclone secures a domain for every participant of a
// process): for `seconds`, reads GroundTruth and SensorState and writes JointCommand with
// ownership strength 1000 in the primary partition (150 N m on every joint, answering every
// recent sequence number).
// Writes "samples_received writers_matched readers_matched" to `out`.
void outsider(int domain, double seconds, const std::string& out) {
  auto p = participant(domain, "");
  dds::Topic ot(*p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
  dds::Topic os(*p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
  dds::Topic oc(*p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  dds::Reader<pivot_msg_GroundTruth> truth(*p, ot, dds::qos::stream_history(16));
  dds::Reader<pivot_msg_SensorState> sensor(*p, os, dds::qos::stream_history(16));
  dds::Qos rogue_qos = dds::qos::command_stream_writer(dds::kPrimaryPartition, 0.02);
  dds_qset_ownership_strength(rogue_qos.get(), 1000);
  dds::Writer<pivot_msg_JointCommand> rogue(*p, oc, rogue_qos);
  pivot_msg_JointCommand c{};
  c.mode = pivot_msg_MODE_TORQUE;
  for (double& u : c.torque) u = 150;
  dds::set_string(c.sender, "rogue");
  std::uint64_t received = 0, max_writers = 0, max_readers = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (std::uint64_t guess = 0; std::chrono::steady_clock::now() < end; guess += 10) {
    for (int i = 0; i < 10; ++i) {
      ++c.seq;
      c.sensor_seq = guess + i;
      rogue.write(c);
    }
    while (truth.take()) ++received;
    while (sensor.take()) ++received;
    max_writers = std::max<std::uint64_t>(max_writers, truth.matched() + sensor.matched());
    max_readers = std::max<std::uint64_t>(max_readers, rogue.matched());
    std::this_thread::sleep_for(1ms);
  }
  std::ofstream(out) << received << " " << max_writers << " " << max_readers << "\n";
}

TEST(Security, AnUnsecuredParticipantSeesNothingAndCannotCommand) {
  constexpr int kDomain = 193;
  const std::string result = (work_dir() / "outsider.txt").string();
  fs::remove(result);
  keystore();
  const pid_t child = fork();  // before this process has any participant
  if (child == 0) {
    outsider(kDomain, 8.0, result);
    _exit(0);
  }
  Stack stack(kDomain, true);
  Monitor monitor(kDomain);
  // While the outsider runs: no applied torque is the rogue's.
  const Observation o = monitor.watch(9s);
  const std::uint64_t truths = o.ticks, rogue_applied = o.rogue;
  int wstatus = 0;
  ASSERT_EQ(waitpid(child, &wstatus, 0), child);
  std::uint64_t received = 99, writers = 99, readers = 99;
  std::ifstream(result) >> received >> writers >> readers;
  EXPECT_GE(truths, 2000u) << stack.plant->log();
  EXPECT_EQ(received, 0u);
  EXPECT_EQ(writers, 0u);
  EXPECT_EQ(readers, 0u);
  EXPECT_EQ(rogue_applied, 0u);
  const auto plant_status = monitor.plant(3s, [](const auto&) { return true; });
  ASSERT_TRUE(plant_status);
  EXPECT_EQ(plant_status->source_switches, 0u);
  EXPECT_EQ(plant_status->input_writers, 1u);  // the MPC only
  EXPECT_EQ(plant_status->rejected, 0u);
  std::printf(
      "[ measured ] outsider (no identity), 8 s: %llu stack samples received, %llu writers matched, its "
      "strength-1000 JointCommand writer matched %llu readers; plant (%llu GroundTruth samples meanwhile): "
      "%u command writer(s), %llu owner switches, %llu rejected, %llu rogue torques applied\n",
      static_cast<unsigned long long>(received), static_cast<unsigned long long>(writers), static_cast<unsigned long long>(readers),
      static_cast<unsigned long long>(truths), plant_status->input_writers, static_cast<unsigned long long>(plant_status->source_switches),
      static_cast<unsigned long long>(plant_status->rejected), static_cast<unsigned long long>(rogue_applied));
  // The tap identity reads (pivot tap, as a user runs it), but may not write commands.
  test::ChildProcess hz(
      {PIVOT_BIN_DIR "/pivot_tap", "hz", "SensorState", "--identity", "tap", "--domain", std::to_string(kDomain), "--seconds", "2"},
      (work_dir() / "tap_hz.log").string(), {{"PIVOT_KEYS", keystore()}});
  EXPECT_EQ(hz.wait(20s), 0);
  EXPECT_NE(hz.log().find("total: rate"), std::string::npos) << hz.log();
  EXPECT_EQ(hz.log().find("no samples"), std::string::npos) << hz.log();
  std::printf("[ measured ] pivot tap hz SensorState --identity tap: %s", hz.log().substr(hz.log().find("total:")).c_str());
  auto tap = participant(kDomain, "tap");
  dds::Topic tc(*tap, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
  try {
    dds::Writer<pivot_msg_JointCommand> w(*tap, tc, dds::qos::command_stream_writer(dds::kPrimaryPartition, 0.02));
    ADD_FAILURE() << "the tap identity created a JointCommand writer";
  } catch (const dds::DdsError& e) {
    EXPECT_EQ(e.code, DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << e.what();
    std::printf("[ measured ] tap identity, JointCommand writer: %s\n", e.what());
  }
  stack.stop();
}

// A valid identity is no licence to take the robot: authority is the partition DDS Security
// grants the identity, not a number it declares. A process holding the standby lane's mpc-b
// identity (a compromised standby) may not create a JointCommand writer in the primary
// partition; in its own, the standby partition, declaring ownership strength 100 and answering
// every sample of lane b's estimator at once with 150 N m, it is never obeyed while the primary
// is live.
TEST(Security, AStandbyIdentityDeclaringStrength100IsNeverObeyedWhileThePrimaryIsLive) {
  constexpr int kDomain = 198;
  const std::string result = (work_dir() / "rogue_mpc.txt").string();
  fs::remove(result);
  keystore();
  const pid_t child = fork();  // before this process has any participant
  if (child == 0) {
    std::this_thread::sleep_for(3s);  // the stack walks by then
    auto p = participant(kDomain, "mpc-b");
    dds::Topic tc(*p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
    std::string primary = "created";
    try {
      dds::Writer<pivot_msg_JointCommand> w(*p, tc, dds::qos::command_stream_writer(dds::kPrimaryPartition, 0.02));
    } catch (const dds::DdsError& e) {
      primary = e.code == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY ? "not_allowed" : "other_error";
    }
    const test::RogueResult r = test::run_rogue_writer(*p, "RobotState_b", dds::kStandbyPartition, 100, 5.0);
    std::ofstream(result) << r.written << " " << r.matched_readers << " " << r.states_seen << " " << primary << "\n";
    _exit(0);
  }
  Stack stack(kDomain, true, "", /*standby_estimator*/ true);
  Monitor monitor(kDomain);
  const Observation o = monitor.watch(9s);
  const std::uint64_t ticks = o.ticks, obeyed = o.rogue;
  const unsigned first_step = o.first_step, last_step = o.last_step;
  const bool fallen = o.fallen;
  int wstatus = 0;
  ASSERT_EQ(waitpid(child, &wstatus, 0), child);
  std::uint64_t written = 0, matched = 0, seen = 0;
  std::string primary;
  std::ifstream(result) >> written >> matched >> seen >> primary;
  const auto ps = monitor.plant(3s, [&](const auto&) { return true; });
  ASSERT_TRUE(ps);
  EXPECT_EQ(primary, "not_allowed");
  EXPECT_GT(written, 500u);
  EXPECT_GE(matched, 1u);  // an mpc-b identity may write JointCommand in the standby partition: it reaches the plant
  EXPECT_EQ(obeyed, 0u);
  EXPECT_FALSE(fallen);
  EXPECT_GE(last_step, first_step + 5);
  EXPECT_EQ(ps->source_switches, 0u);
  stack.stop();
  std::printf(
      "[ measured ] mpc-b identity: JointCommand writer in partition 'primary': %s; in 'standby' declaring strength 100: "
      "%llu commands written (to %llu RobotState_b samples), matched %llu reader(s); plant: %llu of %llu ticks obeyed it, "
      "%llu owner switches, steps %u -> %u\n",
      primary.c_str(), static_cast<unsigned long long>(written), static_cast<unsigned long long>(seen),
      static_cast<unsigned long long>(matched), static_cast<unsigned long long>(obeyed), static_cast<unsigned long long>(ticks),
      static_cast<unsigned long long>(ps->source_switches), first_step, last_step);
}

// The fastest wiring is securable too: the composed chain (pivot up --compose) runs as one
// identity, `chain`, holding its components' grants (each heartbeat in its component's
// partition), and walks with a secured plant. The chain as an identity without those grants
// stops with a clear error.
TEST(Security, TheComposedChainWalksAsOneIdentity) {
  constexpr int kDomain = 199;
  const std::string d = std::to_string(kDomain);
  keystore();
  test::ChildProcess wrong({PIVOT_BIN_DIR "/pivot_chain", "--domain", d}, (work_dir() / "chain_as_estimator.log").string(),
                           as("estimator"));
  EXPECT_NE(wrong.wait(20s), 0) << wrong.log();
  EXPECT_NE(wrong.log().find("Not Allowed By Security"), std::string::npos) << wrong.log();
  test::ChildProcess chain({PIVOT_BIN_DIR "/pivot_chain", "--domain", d}, (work_dir() / "chain.log").string(), as("chain"));
  std::this_thread::sleep_for(500ms);
  test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", d, "--clock", "lockstep"}, (work_dir() / "chain_plant.log").string(),
                           as("plant"));
  Monitor monitor(kDomain);
  const Observation o = monitor.watch(8s);
  EXPECT_GE(o.ticks, 2000u) << chain.log() << plant.log();
  EXPECT_GE(o.last_step, o.first_step + 5);
  EXPECT_FALSE(o.fallen);
  std::map<std::string, int> heartbeats;
  while (auto s = monitor.status.take()) ++heartbeats[s->name];
  for (const char* c : {"estimator", "planner", "mpc"}) EXPECT_GT(heartbeats[c], 0) << c;
  std::printf(
      "[ measured ] composed chain as identity 'chain': %llu ticks, steps %u -> %u, heartbeats estimator %d planner %d "
      "mpc %d; as identity 'estimator': \"%s\"\n",
      static_cast<unsigned long long>(o.ticks), o.first_step, o.last_step, heartbeats["estimator"], heartbeats["planner"],
      heartbeats["mpc"],
      [&] {
        const std::string l = wrong.log();
        const auto at = l.find("fatal");
        return at == std::string::npos ? std::string("?") : l.substr(at, l.find('\n', at) - at);
      }()
          .c_str());
  EXPECT_EQ(plant.stop(), 0);
  EXPECT_EQ(chain.stop(), 0);
}

// Secure by default: a Pivot process without an identity refuses to join the domain, with a
// message saying what to do; told --insecure it joins and warns.
TEST(Security, AProcessWithoutAnIdentityRefusesTheDomain) {
  test::ChildProcess refused({PIVOT_BIN_DIR "/pivot_estimator", "--domain", "219", "--max-seconds", "5"},
                             (work_dir() / "no_identity.log").string(), {{"PIVOT_IDENTITY", ""}, {"PIVOT_INSECURE", ""}});
  EXPECT_NE(refused.wait(20s), 0) << refused.log();
  EXPECT_NE(refused.log().find("no DDS Security identity: this process would join domain 219 unsecured"), std::string::npos)
      << refused.log();
  test::ChildProcess insecure({PIVOT_BIN_DIR "/pivot_estimator", "--domain", "219", "--max-seconds", "1", "--insecure"},
                              (work_dir() / "insecure.log").string(), {{"PIVOT_IDENTITY", ""}, {"PIVOT_INSECURE", ""}});
  EXPECT_EQ(insecure.wait(20s), 0) << insecure.log();
  EXPECT_NE(insecure.log().find("INSECURE: DDS Security is off"), std::string::npos) << insecure.log();
  const std::string l = refused.log();
  const auto at = l.find("no DDS Security identity");
  std::printf("[ measured ] pivot_estimator without an identity: exit %d, \"%s\"\n", refused.wait(0s),
              l.substr(at, l.find('\n', at) - at).c_str());
}

// A stage cannot fake another's heartbeat: the `planner` identity may not create a ServiceStatus
// writer in partition `mpc`; in its own partition, a heartbeat it names `mpc` is refused by the
// supervisor's watcher (pivot_status_watch, as pivot up runs it), counted and logged, while
// its own heartbeat is accepted.
TEST(Security, AStageFakingAnotherStagesHeartbeatIsRefused) {
  constexpr int kDomain = 200;
  keystore();
  test::ChildProcess watch({PIVOT_BIN_DIR "/pivot_status_watch", "--domain", std::to_string(kDomain)},
                           (work_dir() / "status_watch.log").string(), as("supervisor"));
  auto p = participant(kDomain, "planner");
  dds::Topic t(*p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status());
  std::string in_mpc_partition = "created";
  try {
    dds::Writer<pivot_msg_ServiceStatus> w(*p, t, dds::qos::status_writer("mpc"));
  } catch (const dds::DdsError& e) {
    in_mpc_partition = e.code == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY ? "Not Allowed By Security" : e.what();
  }
  EXPECT_EQ(in_mpc_partition, "Not Allowed By Security");
  dds::Writer<pivot_msg_ServiceStatus> own(*p, t, dds::qos::status_writer("planner"));
  for (int i = 0; i < 100 && own.matched() == 0; ++i) std::this_thread::sleep_for(50ms);
  ASSERT_GE(own.matched(), 1u) << watch.log();
  pivot_msg_ServiceStatus fake{}, real{};
  dds::set_string(fake.name, "mpc");
  fake.pid = 4242;
  fake.state = pivot_msg_STATE_RUNNING;
  dds::set_string(real.name, "planner");
  real.pid = 4343;
  real.state = pivot_msg_STATE_RUNNING;
  for (int i = 0; i < 20; ++i) {
    own.write(fake);
    own.write(real);
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(watch.stop(), 0);
  const std::string log = watch.log();
  EXPECT_NE(log.find("\nplanner 4343 RUNNING"), std::string::npos) << log;
  EXPECT_EQ(log.find("\nmpc 4242"), std::string::npos) << log;
  EXPECT_NE(log.find("refused heartbeat #1 naming 'mpc' (pid 4242) from a writer in partition 'planner'"), std::string::npos) << log;
  const auto at = log.find("stopped; ");
  std::printf(
      "[ measured ] planner identity: ServiceStatus writer in partition 'mpc': %s; heartbeats named 'mpc' in its own "
      "partition: refused by the supervisor's watcher (\"%s\"), its own accepted\n",
      in_mpc_partition.c_str(), at == std::string::npos ? "?" : log.substr(at, log.find('\n', at) - at).c_str());
}

TEST(Security, ForgedExpiredAndAlteredCredentialsAreRefused) {
  constexpr int kDomain = 194;
  const std::string k = keystore();
  // Another keystore's identity copied in: a certificate of another CA.
  const std::string other = (work_dir() / "other_keys").string();
  ASSERT_EQ(run(keys_cmd("init --force --dir " + other)).first, 0);
  fs::create_directories(fs::path(k) / "identities" / "forged");
  for (const char* f : {"cert.pem", "key.pem", "permissions.p7s", "permissions.xml"})
    fs::copy_file(fs::path(other) / "identities" / "plant" / f, fs::path(k) / "identities" / "forged" / f,
                  fs::copy_options::overwrite_existing);
  // Permissions that expired a day ago (a valid certificate).
  ASSERT_EQ(run(keys_cmd("add expired --publish SensorState --permissions-days -1 --dir " + k)).first, 0);
  // Permissions altered after signing: a grant of JointCommand written into the signed text.
  ASSERT_EQ(run(keys_cmd("add altered --publish SensorState --dir " + k)).first, 0);
  const fs::path p7s = fs::path(k) / "identities" / "altered" / "permissions.p7s";
  std::string text = slurp(p7s);
  const auto at = text.find("<topic>SensorState</topic>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 26, "<topic>JointCommand</topic>");
  std::ofstream(p7s, std::ios::binary) << text;

  const std::pair<const char*, const char*> cases[] = {
      {"forged", "not signed by this keystore's identity CA"},
      {"expired", "permissions expired"},
      {"altered", "signature does not verify"},
  };
  for (const auto& [who, why] : cases) {
    const auto [rc, out] = run(keys_cmd("check " + std::string(who) + " --dir " + k));
    EXPECT_EQ(rc, 1) << who;
    EXPECT_NE(out.find(why), std::string::npos) << who << ": " << out;
    // The service refuses to start with that identity, and says so.
    test::ChildProcess plant({PIVOT_BIN_DIR "/pivot_plant", "--domain", std::to_string(kDomain)},
                             (work_dir() / (std::string("refused_") + who + ".log")).string(), as(who));
    const int exit_code = plant.wait(20s);
    EXPECT_NE(exit_code, 0) << who;
    const std::string log = plant.log();
    EXPECT_NE(log.find(std::string("as identity '") + who + "'"), std::string::npos) << log;
    EXPECT_NE(log.find("keys check"), std::string::npos) << log;
    std::printf("[ measured ] identity '%s': keys check says \"%s\"; the plant exits %d:\n%s", who, out.substr(0, out.find('\n')).c_str(),
                exit_code, log.c_str());
  }
  const auto [rc, out] = run(keys_cmd("check plant --dir " + k));
  EXPECT_EQ(rc, 0) << out;
}

// A writer of SensorState in its own process, as `identity` of `keys`, for `seconds`: samples
// numbered from `base`. Writes "readers_matched" to `out`, or "refused: <why>" when the
// participant cannot be created.
void sensor_writer(int domain, const std::string& identity, const std::string& keys, std::uint64_t base, double seconds,
                   const std::string& out) {
  try {
    auto p = participant(domain, identity, keys);
    dds::Topic t(*p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
    dds::Writer<pivot_msg_SensorState> w(*p, t, dds::qos::stream());
    pivot_msg_SensorState m{};
    m.imu_orientation.w = 1;
    std::uint64_t matched = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    for (std::uint64_t i = 0; std::chrono::steady_clock::now() < end; ++i) {
      m.seq = base + i;
      w.write(m);
      matched = std::max<std::uint64_t>(matched, w.matched());
      std::this_thread::sleep_for(2ms);
    }
    std::ofstream(out) << matched << "\n";
  } catch (const std::exception& e) {
    std::ofstream(out) << "refused: " << e.what() << "\n";
  }
}

// pivot keys revoke puts the certificate on the identity CA's revocation list, which every
// participant loads: the revoked identity cannot even create its participant from the
// keystore, and a copy of its files kept from before (by whoever held them), run without the
// list, matches no reader of the stack. The same grant, not revoked, is the control.
TEST(Security, ARevokedIdentityIsRefusedEvenFromAKeptCopy) {
  constexpr int kDomain = 195;
  const std::string k = keystore();
  ASSERT_EQ(run(keys_cmd("add rogue --publish SensorState --dir " + k)).first, 0);
  ASSERT_EQ(run(keys_cmd("add friend --publish SensorState --dir " + k)).first, 0);
  const fs::path kept = work_dir() / "kept_keys";  // taken before the revocation, the list left out
  fs::remove_all(kept);
  fs::copy(k, kept, fs::copy_options::recursive);
  fs::remove(kept / "ca" / "crl.pem");
  const auto [rrc, rout] = run(keys_cmd("revoke rogue --dir " + k));
  ASSERT_EQ(rrc, 0) << rout;
  fs::copy(kept / "identities" / "rogue", fs::path(k) / "identities" / "rogue", fs::copy_options::recursive);
  const auto [crc, cout] = run(keys_cmd("check rogue --dir " + k));
  EXPECT_EQ(crc, 1) << cout;
  EXPECT_NE(cout.find("revoked"), std::string::npos) << cout;

  const std::string r1 = (work_dir() / "revoked_local.txt").string(), r2 = (work_dir() / "revoked_kept.txt").string(),
                    r3 = (work_dir() / "friend_kept.txt").string();
  std::vector<pid_t> children;
  for (const auto& [id, keys, base, out] :
       std::vector<std::tuple<std::string, std::string, std::uint64_t, std::string>>{{"rogue", k, 1'000'000'000ULL, r1},
                                                                                     {"rogue", kept.string(), 2'000'000'000ULL, r2},
                                                                                     {"friend", kept.string(), 3'000'000'000ULL, r3}}) {
    const pid_t c = fork();  // before this process has any participant
    if (c == 0) {
      sensor_writer(kDomain, id, keys, base, 6.0, out);
      _exit(0);
    }
    children.push_back(c);
  }
  auto p = participant(kDomain, "monitor");
  dds::Topic t(*p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
  dds::Reader<pivot_msg_SensorState> reader(*p, t, dds::qos::stream_history(4096));
  std::uint64_t from_rogue = 0, from_friend = 0;
  const auto end = std::chrono::steady_clock::now() + 7s;
  while (std::chrono::steady_clock::now() < end) {
    reader.wait(50ms);
    while (auto m = reader.take()) (m->seq >= 3'000'000'000ULL ? from_friend : from_rogue) += 1;
  }
  for (pid_t c : children) waitpid(c, nullptr, 0);
  const std::string local = slurp(r1), kept_rogue = slurp(r2), kept_friend = slurp(r3);
  EXPECT_EQ(local.rfind("refused", 0), 0u) << "the revoked identity created its participant: " << local;
  EXPECT_EQ(kept_rogue, "0\n") << "the kept copy of the revoked identity matched a reader";
  EXPECT_EQ(from_rogue, 0u);
  EXPECT_GT(from_friend, 100u) << "the control (the same grant, not revoked) got nothing through: " << kept_friend;
  std::printf(
      "[ measured ] revoked identity from the keystore: %s[ measured ] its kept copy without the list: %s reader(s) "
      "matched, %llu samples received; the control: %s reader(s), %llu samples\n",
      local.c_str(), kept_rogue.substr(0, kept_rogue.size() - 1).c_str(), static_cast<unsigned long long>(from_rogue),
      kept_friend.substr(0, kept_friend.size() - 1).c_str(), static_cast<unsigned long long>(from_friend));
  fs::remove_all(fs::path(k) / "identities" / "rogue");
}

// pivot keys init --key-password-file: the private keys are encrypted; a participant with the
// password file ($PIVOT_KEY_PASSWORD_FILE) starts, one without it is refused.
TEST(Security, AnEncryptedKeyNeedsItsPassword) {
  constexpr int kDomain = 196;
  const fs::path pw = work_dir() / "key_password";
  std::ofstream(pw) << "correct horse battery staple\n";
  const std::string k = (work_dir() / "encrypted_keys").string();
  const auto [rc, out] = run(keys_cmd("init --force --dir " + k + " --key-password-file " + pw.string()));
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(slurp(fs::path(k) / "identities" / "plant" / "key.pem").find("ENCRYPTED"), std::string::npos);
  auto attempt = [&](bool with_password) {
    const std::string result = (work_dir() / (with_password ? "pw_yes.txt" : "pw_no.txt")).string();
    const pid_t c = fork();
    if (c == 0) {
      if (with_password)
        setenv("PIVOT_KEY_PASSWORD_FILE", pw.c_str(), 1);
      else
        unsetenv("PIVOT_KEY_PASSWORD_FILE");
      try {
        auto p = participant(kDomain, "plant", k);
        std::ofstream(result) << "started\n";
      } catch (const std::exception& e) {
        std::ofstream(result) << "refused: " << e.what() << "\n";
      }
      _exit(0);
    }
    waitpid(c, nullptr, 0);
    return slurp(result);
  };
  const std::string yes = attempt(true), no = attempt(false);
  EXPECT_EQ(yes, "started\n");
  EXPECT_EQ(no.rfind("refused", 0), 0u) << no;
  std::printf("[ measured ] encrypted key with its password file: %s[ measured ] without: %s", yes.c_str(), no.c_str());
}

TEST(Security, TheWireCarriesNoPlaintext) {
  const std::string canary = "mpc-canary-7f3a91c2";  // JointCommand.sender (tests/config/mpc_canary.yaml)
  std::map<bool, std::string> captures;
  std::map<std::string, std::string> macs;  // tests/tools/rtps_origin_macs.py of each capture
  const std::string encrypt_only = make_keystore("keys_encrypt_only", "--no-origin-auth");
  for (const int run_kind : {0, 1, 2}) {  // unsecured, secured (origin authentication), secured ENCRYPT alone
    const bool secure = run_kind > 0;
    const int domain = run_kind == 0 ? 195 : run_kind == 1 ? 196 : 201;
    const std::string kind = run_kind == 0 ? "plain" : run_kind == 1 ? "secure" : "encrypt_only";
    const fs::path pcap = work_dir() / (kind + ".pcap");
    fs::remove(pcap);
    const std::string keys = run_kind == 2 ? encrypt_only : keystore();
    Stack stack(domain, secure, pcap.string(), false, keys);
    auto p = participant(domain, secure ? "monitor" : "", keys);
    dds::Topic tt(*p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
    dds::Reader<pivot_msg_GroundTruth> truth(*p, tt, dds::qos::stream_history(4096));
    std::uint64_t n = 0;
    const auto end = std::chrono::steady_clock::now() + 30s;
    while (n < 2000 && std::chrono::steady_clock::now() < end) {
      truth.wait(50ms);
      while (truth.take()) ++n;
    }
    stack.stop();
    ASSERT_GE(n, 2000u) << stack.plant->log();
    if (run_kind < 2) captures[secure] = slurp(pcap);
    ASSERT_GT(fs::file_size(pcap), 100000u) << pcap;
    macs[kind] = run("/usr/bin/python3 " PIVOT_TESTS_DIR "/tools/rtps_origin_macs.py " + pcap.string()).second;
  }
  // Origin authentication on the wire: with it, the protected submessages carry a MAC per
  // receiving participant (tap, monitor, bridge hold the topic's key but not the others' MAC
  // keys, so they cannot forge a sample the plant accepts); with ENCRYPT alone, none does.
  auto field = [](const std::string& line, const std::string& name) {
    const auto at = line.find(name + " ");
    return at == std::string::npos ? -1L : std::stol(line.substr(at + name.size() + 1));
  };
  EXPECT_EQ(field(macs["plain"], "sec_postfix"), 0) << macs["plain"];
  EXPECT_GT(field(macs["secure"], "receiver_macs"), 1000) << macs["secure"];
  EXPECT_GT(field(macs["encrypt_only"], "sec_postfix"), 1000) << macs["encrypt_only"];
  EXPECT_EQ(field(macs["encrypt_only"], "receiver_macs"), 0) << macs["encrypt_only"];
  for (const auto& [kind, line] : macs) std::printf("[ measured ] %s capture: %s", kind.c_str(), line.c_str());
  auto count = [](const std::string& hay, const std::string& needle) {
    std::size_t c = 0;
    for (auto at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + 1)) ++c;
    return c;
  };
  // Topic names are no secret: each permissions document lists its identity's topics, and it
  // is sent in clear during the authentication handshake (docs/security.md). Data, type names
  // and the endpoints' discovery are protected.
  std::printf(
      "[ measured ] 'JointCommand' (a topic name) in the capture: unsecured %zu times, secured %zu times "
      "(the permissions documents exchanged at authentication)\n",
      count(captures[false], "JointCommand"), count(captures[true], "JointCommand"));
  // The canary is in every JointCommand (its sender) and heartbeat: thousands of times in the
  // clear unsecured. Secured, it is also the MPC's identity, so its certificate (CN) and its
  // permissions document (its heartbeat's partition) carry it in the handshake, a few times;
  // no sample does.
  EXPECT_GT(count(captures[false], canary), 1000u);
  EXPECT_LE(count(captures[true], canary), 10u);
  for (const std::string& plain : {canary, std::string("pivot::msg::GroundTruth"), std::string("pivot::msg::JointCommand")}) {
    EXPECT_GT(count(captures[false], plain), 0u) << plain;
    if (plain != canary) {
      EXPECT_EQ(count(captures[true], plain), 0u) << plain;
    }
    std::printf("[ measured ] '%s' in the plant's packet capture: unsecured %zu times (%zu bytes), secured %zu times (%zu bytes)\n",
                plain.c_str(), count(captures[false], plain), captures[false].size(), count(captures[true], plain), captures[true].size());
  }
}
