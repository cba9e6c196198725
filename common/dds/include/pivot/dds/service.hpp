#pragma once
// Plumbing every service shares: the command line (--config, --domain, --max-seconds and the
// service's own --flag VALUE options), SIGINT/SIGTERM, the stop flag, the exit codes and the
// wall clock of message time stamps.
//
// Exit codes of service_main: those of every Pivot program (pivot/cli/program_main.hpp): what the
// body returns (0: stopped normally); 2: bad command line; 3: configuration error; 1: any other.
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pivot/cli/command_line.hpp"
#include "pivot/cli/program_main.hpp"
#include "pivot/config/service_section.hpp"
#include "pivot/dds/status.hpp"
#include "pivot/realtime/cpu_placement.hpp"
#include "pivot/realtime/idle_poller.hpp"

namespace pivot::dds {

// A service-specific option: "--flag VALUE", checked by `check` at parse time (a CLI11 validator,
// e.g. CLI::Range(1, 65535) or cli::Positive; none: any text, which the body checks).
struct ServiceOption {
  std::string flag;
  std::string help;
  CLI::Validator check{};
};

struct ServiceSpec {
  std::string name;                    // log name and program name ("plant" -> pivot_plant)
  std::string default_config;          // file name under deploy/config (resolve_config)
  std::string description;             // one line for --help
  std::vector<ServiceOption> options;  // service-specific
};

struct ServiceArgs {
  std::string config;                          // YAML config path (resolved)
  std::optional<int> domain;                   // overrides the config
  double max_seconds = 0;                      // run for at most this long (0: until stopped)
  std::map<std::string, std::string> options;  // given service-specific options
  std::optional<std::string> option(const std::string& flag) const {
    auto it = options.find(flag);
    return it == options.end() ? std::nullopt : std::optional<std::string>(it->second);
  }
};

using UsageError = cli::UsageError;  // exits 2 (pivot/cli/program_main.hpp)

// Parses the command line; throws UsageError (bad flag or value), returns nothing for --help.
std::optional<ServiceArgs> parse_service_args(int argc, char** argv, const ServiceSpec& spec);
std::string service_usage(const ServiceSpec& spec);

// Sets the log name, installs the stop handlers, parses the command line and runs `body`,
// mapping errors to the exit codes above.
int service_main(int argc, char** argv, const ServiceSpec& spec, const std::function<int(const ServiceArgs&)>& body);
// Runs `body` with parsed arguments, mapping its errors to the exit codes above (logged).
int run_service_body(const ServiceSpec& spec, const std::function<int(const ServiceArgs&)>& body, const ServiceArgs& args);

// Carries out a service's placement (cores, SCHED_FIFO, mlockall) and logs what was applied
// and what the system did not permit. Call before the first participant.
// FifoAt::Later: SCHED_FIFO only at enter_realtime(), once the participant and its endpoints
// exist (a restarted stage must not starve the running ones while it starts).
void place_service(const CpuPlacement& placement, FifoAt fifo = FifoAt::Now);
// The service's threads (its own and Cyclone's) to SCHED_FIFO, logged like place_service.
void enter_realtime(const CpuPlacement& placement);
// After the first participant: Cyclone's receive threads at placement.receive_fifo_priority
// (when set), logged like place_service.
void place_receive_threads(const CpuPlacement& placement);
// A thread the service starts later (e.g. the plant's backup tick) on its own cores and
// priority: the calling thread only; logged like place_service, each line naming `thread`.
void place_thread(const CpuPlacement& placement, const std::string& thread);

// The placement's idle_poll_cpus kept out of their idle halt for as long as the result lives
// (none: null), logged like place_service.
std::unique_ptr<IdlePoller> keep_cores_awake(const CpuPlacement& placement);

// Installs SIGINT/SIGTERM handlers that set the stop flag.
void install_stop_handlers();
bool stop_requested();
// Sets the stop flag, as a signal does (a composed process stopping all its components).
void request_stop();

inline std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Seconds on the steady clock since the first call: the injected time of the decision classes.
double steady_seconds();

}  // namespace pivot::dds
