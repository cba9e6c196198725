// pivot_estop: the operator's emergency stop (EStop) to a running plant or hardware driver.
// Engages (or with --release releases) the plant's latched e-stop, waits for the plant to
// acknowledge it, then for GroundTruth to show it (a hardware driver without GroundTruth:
// the acknowledgement alone). Exit: 0 carried out, 2 bad command line, 3 no plant on the domain
// or no acknowledgement, 4 the plant did not show the new state within the wait.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "EStop.h"
#include "GroundTruth.h"
#include "pivot/cli/command_line.hpp"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/service.hpp"

using namespace pivot;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  std::optional<int> domain;
  double wait_s = 5;
  EStopSample cmd;
  cmd.reason = "operator";
  cmd.sender = "pivot estop";
  CLI::App app(
      "Engages (or with --release releases) the emergency stop of every plant on the domain; waits for the plants' "
      "acknowledgement.",
      "pivot_estop");
  bool release = false;
  app.add_flag("--release", release, "release the stop instead");
  app.add_option("--reason", cmd.reason, "why, for the plants' logs (at most 63 characters)")
      ->check([](const std::string& r) { return r.size() > 63 ? std::string("at most 63 characters") : std::string(); })
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (default $PIVOT_DOMAIN or 0)")->check(cli::DomainId);
  app.add_option("--wait", wait_s, "wait this long for the plants [s], (0, 60]")
      ->check(cli::number_check(
          "(0,60]", [](double w) { return w > 0 && w <= 60; }, "a wait in (0, 60] s"))
      ->capture_default_str();
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  cmd.engage = !release;
  cmd.seq = static_cast<std::uint64_t>(dds::wall_ns());
  try {
    dds::ensure_loopback_config();
    const int d = dds::domain_from_env(domain.value_or(0));
    dds::Participant p(d);
    dds::Topic t_estop(p, &pivot_msg_EStop_desc, "EStop", dds::qos::command());
    dds::Topic t_truth(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
    dds::Writer<pivot_msg_EStop> writer(p, t_estop, dds::qos::command());
    dds::Reader<pivot_msg_GroundTruth> truth(p, t_truth, dds::qos::stream_history(16));
    const auto deadline = Clock::now() + std::chrono::duration<double>(wait_s);
    while (writer.matched() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (writer.matched() == 0) {
      std::fprintf(stderr, "pivot estop: no plant reads EStop on domain %d (is the stack up?)\n", d);
      return 3;
    }
    writer.write(dds::to_msg(cmd));
    if (dds_wait_for_acks(writer.get(), DDS_SECS(2)) != DDS_RETCODE_OK) {
      std::fprintf(stderr, "pivot estop: the plant did not acknowledge within 2 s\n");
      return 3;
    }
    bool any_truth = false;
    while (Clock::now() < deadline) {
      while (auto g = truth.take()) {
        any_truth = true;
        if (g->estopped == cmd.engage) {
          std::printf("pivot estop: %s on domain %d (sample %llu)\n", cmd.engage ? "ENGAGED" : "released", d,
                      static_cast<unsigned long long>(g->seq));
          return 0;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!any_truth) {
      std::printf("pivot estop: %s acknowledged on domain %d (no GroundTruth: a hardware driver?)\n", cmd.engage ? "engage" : "release", d);
      return 0;
    }
    std::fprintf(stderr, "pivot estop: the plant acknowledged but GroundTruth does not show the e-stop %s\n",
                 cmd.engage ? "engaged" : "released");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pivot estop: %s\n", e.what());
    return 1;
  }
}
