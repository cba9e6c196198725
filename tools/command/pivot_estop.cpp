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
#include "pivot/dds/convert.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/service.hpp"

using namespace pivot;
using Clock = std::chrono::steady_clock;

namespace {
const char* kUsage = "usage: pivot_estop [--release] [--reason TEXT] [--domain N] [--wait S]\n";
}

int main(int argc, char** argv) {
  std::optional<int> domain;
  double wait_s = 5;
  EStopSample cmd;
  cmd.reason = "operator";
  cmd.sender = "pivot estop";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    try {
      if (a == "--release")
        cmd.engage = false;
      else if (a == "--reason" && has_value)
        cmd.reason = argv[++i];
      else if (a == "--domain" && has_value)
        domain = std::stoi(argv[++i]);
      else if (a == "--wait" && has_value)
        wait_s = std::stod(argv[++i]);
      else if (a == "-h" || a == "--help")
        return std::printf("%s", kUsage), 0;
      else
        throw std::invalid_argument("unknown argument '" + a + "'");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pivot estop: %s\n%s", e.what(), kUsage);
      return 2;
    }
  }
  if (cmd.reason.size() > 63 || (domain && (*domain < 0 || *domain > 232)) || !(wait_s > 0 && wait_s <= 60)) {
    std::fprintf(stderr, "pivot estop: --reason at most 63 characters, --domain 0..232, --wait in (0, 60] s\n%s", kUsage);
    return 2;
  }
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
