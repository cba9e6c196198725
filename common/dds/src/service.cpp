#include "pivot/dds/service.hpp"

#include "pivot/dds/fault_switch.hpp"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "pivot/cli/command_line.hpp"
#include "pivot/config/yaml_reader.hpp"
#include "pivot/log.hpp"
#include "pivot/realtime/cpu_placement.hpp"

namespace pivot::dds {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

void log_placement(const PlacementOutcome& o, const std::string& thread = "") {
  const std::string prefix = thread.empty() ? "placement: " : "placement of " + thread + ": ";
  for (const std::string& a : o.applied) log::info(prefix, a);
  for (const std::string& s : o.skipped) log::warn(prefix, s);
}
}  // namespace

void install_stop_handlers() {
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
}

bool stop_requested() { return g_stop; }
void request_stop() { g_stop = true; }

double steady_seconds() {
  static const auto start = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

namespace {
// The service's command line on CLI11 (pivot/cli/command_line.hpp); the body's options are strings
// it checks itself (a UsageError from the body exits 2 like a parse error).
struct ServiceCommandLine {
  CLI::App app;
  ServiceArgs args;
  std::string config;
  std::map<std::string, std::string> given;
  bool insecure = false;

  explicit ServiceCommandLine(const ServiceSpec& spec)
      : app(spec.description + " Defaults from deploy/config/" + spec.default_config + ".", "pivot_" + spec.name) {
    args.config = resolve_config(spec.default_config);
    app.add_option("--config", config, "the service's YAML file (default deploy/config/" + spec.default_config + ")");
    app.add_option("--domain", args.domain, "DDS domain id (overrides the config)")->check(cli::DomainId);
    app.add_option("--max-seconds", args.max_seconds, "run for at most this long (0: until stopped)")->check(cli::NonNegative);
    app.add_flag("--insecure", insecure, "DDS Security off for this process (it warns)");
    for (const ServiceOption& o : spec.options) app.add_option(o.flag, given[o.flag], o.help)->check(o.check);
  }
  ServiceArgs finish() {
    if (!config.empty()) args.config = resolve_config(config);
    if (insecure) setenv("PIVOT_INSECURE", "1", 1);  // pivot/dds/security.hpp
    for (const auto& [flag, value] : given)
      if (app.count(flag) > 0) args.options[flag] = value;
    return args;
  }
};
}  // namespace

std::string service_usage(const ServiceSpec& spec) { return ServiceCommandLine(spec).app.help(); }

std::optional<ServiceArgs> parse_service_args(int argc, char** argv, const ServiceSpec& spec) {
  ServiceCommandLine c(spec);
  try {
    c.app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  return c.finish();
}

void place_service(const CpuPlacement& placement, FifoAt fifo) { log_placement(apply_cpu_placement(placement, fifo)); }

void enter_realtime(const CpuPlacement& placement) { log_placement(enter_fifo(placement)); }

void place_receive_threads(const CpuPlacement& placement) {
  const std::vector<std::string> names = {"recv", "recvUC", "recvMC"};
  // The threads name themselves once they run: a participant just created may not show them yet.
  PlacementOutcome o;
  if (placement.receive_fifo_priority > 0) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      o = set_thread_priority(names, placement.receive_fifo_priority);
      if (o.threads_found > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    log_placement(o);
  }
  if (!placement.receive_cpus.empty()) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      o = set_thread_cpus(names, placement.receive_cpus);
      if (o.threads_found > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    log_placement(o);
  }
}

std::unique_ptr<IdlePoller> keep_cores_awake(const CpuPlacement& placement) {
  if (placement.idle_poll_cpus.empty()) return nullptr;
  auto p = std::make_unique<IdlePoller>(placement.idle_poll_cpus);
  log::info("placement: ", p->spinners(), " core(s) kept out of their idle halt (idle_poll_cpus)");
  for (const std::string& pr : p->problems()) log::warn("placement: ", pr);
  return p;
}

void place_thread(const CpuPlacement& placement, const std::string& thread) { log_placement(apply_cpu_placement(placement), thread); }

int service_main(int argc, char** argv, const ServiceSpec& spec, const std::function<int(const ServiceArgs&)>& body) {
  log::service_name() = spec.name;
  install_stop_handlers();
  if (install_fault_switch()) log::warn("fault injection armed ($PIVOT_FAULT_INJECTION=1): SIGUSR1 toggles garbage answers, SIGUSR2 mute");
  std::optional<ServiceArgs> args;
  try {
    args = parse_service_args(argc, argv, spec);
  } catch (const UsageError& e) {
    std::cerr << "pivot_" << spec.name << ": " << e.what() << "\n(pivot_" << spec.name << " --help lists the options)\n";
    return cli::kUsageExit;
  }
  if (!args) {
    std::cout << service_usage(spec);
    return 0;
  }
  return run_service_body(spec, body, *args);
}

int run_service_body(const ServiceSpec& spec, const std::function<int(const ServiceArgs&)>& body, const ServiceArgs& args) {
  return cli::run_body("pivot_" + spec.name, [&] { return body(args); });
}

}  // namespace pivot::dds
