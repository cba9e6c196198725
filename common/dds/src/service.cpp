#include "pivot/dds/service.hpp"

#include <signal.h>

#include <cstdlib>
#include <iostream>

namespace pivot::dds {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

void install_stop_handlers() {
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
}

bool stop_requested() { return g_stop; }

ServiceArgs parse_service_args(int argc, char** argv, const std::string& name, const std::string& default_config) {
  ServiceArgs a;
  a.config = default_config;
  auto usage = [&](int code) {
    std::cerr << "usage: " << name << " [--config FILE] [--domain N] [--max-seconds S]\n";
    std::exit(code);
  };
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(2);
      return argv[++i];
    };
    try {
      if (s == "--config") a.config = value();
      else if (s == "--domain") a.domain = std::stoi(value());
      else if (s == "--max-seconds") a.max_seconds = std::stod(value());
      else if (s == "-h" || s == "--help") usage(0);
      else {
        std::cerr << name << ": unknown argument '" << s << "'\n";
        usage(2);
      }
    } catch (const std::logic_error&) {
      std::cerr << name << ": bad value for " << s << "\n";
      usage(2);
    }
  }
  return a;
}

}  // namespace pivot::dds
