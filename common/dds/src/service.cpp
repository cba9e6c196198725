#include "pivot/dds/service.hpp"

#include "pivot/dds/fault_switch.hpp"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/log.hpp"
#include "pivot/realtime/cpu_placement.hpp"

namespace pivot::dds {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

double number(const std::string& flag, const std::string& v) {
  std::size_t used = 0;
  double d = 0;
  try {
    d = std::stod(v, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(d)) throw UsageError("bad value '" + v + "' for " + flag);
  return d;
}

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

std::string service_usage(const ServiceSpec& spec) {
  std::string u = "usage: pivot_" + spec.name + " [--config FILE] [--domain N] [--max-seconds S] [--insecure]";
  for (const auto& [flag, help] : spec.options) u += " [" + flag + " VALUE]";
  u += "\n  " + spec.description + " Defaults from deploy/config/" + spec.default_config + ".\n";
  for (const auto& [flag, help] : spec.options) u += "  " + flag + ": " + help + "\n";
  return u;
}

std::optional<ServiceArgs> parse_service_args(int argc, char** argv, const ServiceSpec& spec) {
  ServiceArgs a;
  a.config = resolve_config(spec.default_config);
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "-h" || s == "--help") return std::nullopt;
    if (s == "--insecure") {  // DDS Security off for this process: it warns (pivot/dds/security.hpp)
      setenv("PIVOT_INSECURE", "1", 1);
      continue;
    }
    if (i + 1 >= argc) throw UsageError(s.rfind("--", 0) == 0 ? s + " needs a value" : "unknown argument '" + s + "'");
    const std::string v = argv[++i];
    if (s == "--config") {
      a.config = resolve_config(v);
    } else if (s == "--domain") {
      const double d = number(s, v);
      if (d < 0 || d > 232 || d != std::floor(d)) throw UsageError("--domain must be an integer 0..232");
      a.domain = static_cast<int>(d);
    } else if (s == "--max-seconds") {
      a.max_seconds = number(s, v);
      if (a.max_seconds < 0) throw UsageError("--max-seconds must be >= 0");
    } else {
      bool known = false;
      for (const auto& o : spec.options) known = known || o.first == s;
      if (!known) throw UsageError("unknown argument '" + s + "'");
      a.options[s] = v;
    }
  }
  return a;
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

void place_thread(const CpuPlacement& placement, const std::string& thread) { log_placement(apply_cpu_placement(placement), thread); }

int service_main(int argc, char** argv, const ServiceSpec& spec, const std::function<int(const ServiceArgs&)>& body) {
  log::service_name() = spec.name;
  install_stop_handlers();
  if (install_fault_switch()) log::warn("fault injection armed ($PIVOT_FAULT_INJECTION=1): SIGUSR1 toggles garbage answers, SIGUSR2 mute");
  std::optional<ServiceArgs> args;
  try {
    args = parse_service_args(argc, argv, spec);
  } catch (const UsageError& e) {
    std::cerr << "pivot_" << spec.name << ": " << e.what() << "\n" << service_usage(spec);
    return 2;
  }
  if (!args) {
    std::cout << service_usage(spec);
    return 0;
  }
  return run_service_body(spec, body, *args);
}

int run_service_body(const ServiceSpec& spec, const std::function<int(const ServiceArgs&)>& body, const ServiceArgs& args) {
  try {
    return body(args);
  } catch (const UsageError& e) {
    std::cerr << "pivot_" << spec.name << ": " << e.what() << "\n" << service_usage(spec);
    return 2;
  } catch (const ConfigError& e) {
    log::error("configuration error: ", e.what());
    return 3;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return 1;
  }
}

}  // namespace pivot::dds
