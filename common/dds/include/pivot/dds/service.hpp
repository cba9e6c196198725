#pragma once
// Plumbing every service shares: command line (--config, --domain, --max-seconds), SIGINT /
// SIGTERM handling, the stop flag and the wall clock of message time stamps.
#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "Common.h"
#include "pivot/dds/status.hpp"

namespace pivot::dds {

struct ServiceArgs {
  std::string config;          // YAML config path
  std::optional<int> domain;   // overrides the config
  double max_seconds = 0;      // run for at most this long (0: until stopped)
};

// Parses the common flags; exits with a usage message (status 2) on unknown arguments.
ServiceArgs parse_service_args(int argc, char** argv, const std::string& name, const std::string& default_config);
// Installs SIGINT/SIGTERM handlers that set the stop flag.
void install_stop_handlers();
bool stop_requested();

inline std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace pivot::dds
