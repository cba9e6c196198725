// pivot_ddsping: the bare DDS round trip, the floor under the stack's latency. `pong` echoes
// every sample of topic PivotPing back on PivotPong; `ping` sends SensorState-sized samples
// (the SensorState type itself) one at a time and times each round trip with the steady
// clock. Same QoS as the 1 kHz streams. Used by `pivot bench` (same machine) and the
// multi-host test (across a veth link between network namespaces).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "SensorState.h"
#include "pivot/cli/command_line.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/service.hpp"

using namespace pivot;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  CLI::App app(
      "The bare DDS round trip of SensorState-sized samples: `pong` echoes PivotPing on PivotPong, `ping` times "
      "each round trip.",
      "pivot_ddsping");
  std::string role;
  int domain = dds::domain_from_env(0), count = 2000;
  double rate = 1000, seconds = 0;
  std::string json;
  app.add_option("role", role, "ping | pong")->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--domain", domain, "DDS domain id (default $PIVOT_DOMAIN or 0)")->check(cli::DomainId);
  app.add_option("--count", count, "round trips")->check(cli::PositiveInteger)->capture_default_str();
  app.add_option("--rate", rate, "samples per second")->check(cli::Positive)->capture_default_str();
  app.add_option("--seconds", seconds, "stop after this long (0: after --count)")->check(cli::NonNegative);
  app.add_option("--json", json, "write the figures to this file");
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  const bool ping = role == "ping";
  dds::install_stop_handlers();
  try {
    dds::Participant p(domain);
    dds::Topic t_ping(p, &pivot_msg_SensorState_desc, "PivotPing", dds::qos::stream());
    dds::Topic t_pong(p, &pivot_msg_SensorState_desc, "PivotPong", dds::qos::stream());
    if (!ping) {
      dds::Reader<pivot_msg_SensorState> in(p, t_ping, dds::qos::stream_history(64));
      dds::Writer<pivot_msg_SensorState> out(p, t_pong, dds::qos::stream());
      std::fprintf(stderr, "pivot_ddsping: pong running on domain %d\n", domain);
      const auto start = Clock::now();
      long n = 0;
      while (!dds::stop_requested() && (seconds <= 0 || Clock::now() - start < std::chrono::duration<double>(seconds))) {
        if (!in.wait(std::chrono::milliseconds(50))) continue;
        while (auto s = in.take()) {
          out.write(*s);
          ++n;
        }
      }
      std::fprintf(stderr, "pivot_ddsping: echoed %ld samples\n", n);
      return 0;
    }
    dds::Writer<pivot_msg_SensorState> out(p, t_ping, dds::qos::stream());
    dds::Reader<pivot_msg_SensorState> in(p, t_pong, dds::qos::stream_history(64));
    const auto wait_end = Clock::now() + std::chrono::seconds(20);
    while ((out.matched() == 0 || in.matched() == 0) && Clock::now() < wait_end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (out.matched() == 0 || in.matched() == 0) {
      std::fprintf(stderr, "pivot_ddsping: no pong on domain %d\n", domain);
      return 4;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::vector<double> rtt;
    int lost = 0;
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
    auto next = Clock::now();
    for (int i = 0; i < count && !dds::stop_requested(); ++i) {
      pivot_msg_SensorState s{};
      s.seq = static_cast<std::uint64_t>(i) + 1;
      const auto t0 = Clock::now();
      out.write(s);
      bool got = false;
      while (!got && Clock::now() - t0 < std::chrono::milliseconds(200)) {
        in.wait(std::chrono::milliseconds(5));
        while (auto r = in.take())
          if (r->seq == s.seq) got = true;
      }
      if (got)
        rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      else
        ++lost;
      next += period;
      std::this_thread::sleep_until(next);
    }
    std::sort(rtt.begin(), rtt.end());
    auto pct = [&](double q) { return rtt.empty() ? 0.0 : rtt[std::min(rtt.size() - 1, static_cast<std::size_t>(q / 100 * rtt.size()))]; };
    std::printf(
        "DDS round trip (SensorState, %zu bytes in memory) on domain %d: p50 %.1f us  p99 %.1f us  max %.1f us  (%zu replies, %d lost)\n",
        sizeof(pivot_msg_SensorState), domain, pct(50), pct(99), rtt.empty() ? 0.0 : rtt.back(), rtt.size(), lost);
    if (!json.empty()) {
      std::ofstream j(json);
      j << "{\"p50\": " << pct(50) << ", \"p99\": " << pct(99) << ", \"max\": " << (rtt.empty() ? 0.0 : rtt.back())
        << ", \"count\": " << rtt.size() << ", \"lost\": " << lost << "}\n";
    }
    return rtt.empty() ? 4 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pivot_ddsping: %s\n", e.what());
    return 1;
  }
}
