// pivot_simctl: one SimControl command to a running simulated plant (pivot push, pause,
// resume, reset, clock). Waits for the plant's reader, writes the command reliably, then
// watches the plant's ServiceStatus for a refusal (its rejected counter and last_error).
// Exit: 0 carried out, 2 bad command line, 3 no plant on the domain, 4 refused by the plant.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "ServiceStatus.h"
#include "SimControl.h"
#include "pivot/cli/command_line.hpp"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/plant/sim_command_line.hpp"

using namespace pivot;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int domain = dds::domain_from_env(0);
  double wait_s = 5;
  std::vector<std::string> words;
  CLI::App app(
      "One SimControl command to a running simulated plant (push, pause, resume, reset, clock); waits for the plant and reports a refusal.",
      "pivot_simctl");
  app.add_option("--domain", domain, "DDS domain id (default $PIVOT_DOMAIN or 0)")->check(cli::DomainId);
  app.add_option("--wait", wait_s, "wait this long for the stack [s]")->check(cli::Positive)->capture_default_str();
  app.allow_extras();  // the command's own words (sim_command_usage())
  app.footer("COMMAND: " + sim_command_usage());
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  words = app.remaining();

  SimControlSample cmd;
  try {
    cmd = parse_sim_command(words);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pivot simctl: %s\nusage: pivot_simctl [--domain N] [--wait S] COMMAND\n  %s\n", e.what(),
                 sim_command_usage().c_str());
    return 2;
  }
  cmd.seq = static_cast<std::uint64_t>(dds::wall_ns());
  try {
    dds::ensure_loopback_config();
    dds::Participant p(domain);
    dds::Topic t_control(p, &pivot_msg_SimControl_desc, "SimControl", dds::qos::command());
    dds::Topic t_status(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status());
    dds::Writer<pivot_msg_SimControl> writer(p, t_control, dds::qos::command());
    dds::Reader<pivot_msg_ServiceStatus> status(p, t_status, dds::qos::status_reader());
    const auto deadline = Clock::now() + std::chrono::duration<double>(wait_s);
    while (writer.matched() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (writer.matched() == 0) {
      std::fprintf(stderr, "pivot simctl: no plant reads SimControl on domain %d (is the stack up? pivot up)\n", domain);
      return 3;
    }
    // The plant's counters before the command (transient-local: its last heartbeat is here).
    std::uint64_t rejected_before = 0;
    bool seen = false;
    for (int i = 0; i < 50 && !seen; ++i) {
      while (auto s = status.take())
        if (std::string(s->name) == "plant") {
          rejected_before = s->rejected;
          seen = true;
        }
      if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    writer.write(dds::to_msg(cmd));
    if (dds_wait_for_acks(writer.get(), DDS_SECS(2)) != DDS_RETCODE_OK) {
      std::fprintf(stderr, "pivot simctl: the plant did not acknowledge the command within 2 s\n");
      return 3;
    }
    // A refusal shows in the plant's next heartbeats (ServiceStatus.rejected, last_error).
    const auto watch_end = Clock::now() + std::chrono::milliseconds(1200);
    while (seen && Clock::now() < watch_end) {
      while (auto s = status.take())
        if (std::string(s->name) == "plant" && s->rejected > rejected_before &&
            std::string(s->last_error).find("SimControl") != std::string::npos) {
          std::fprintf(stderr, "pivot simctl: refused by the plant: %s\n", s->last_error);
          return 4;
        }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::printf("pivot simctl: %s sent to the plant on domain %d%s\n", words[0].c_str(), domain,
                seen ? "" : " (no plant heartbeat seen: a refusal would not show here)");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pivot simctl: %s\n", e.what());
    return 1;
  }
}
