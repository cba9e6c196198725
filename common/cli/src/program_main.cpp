#include "pivot/cli/program_main.hpp"

#include <iostream>

#include "pivot/cli/command_line.hpp"
#include "pivot/config/yaml_reader.hpp"
#include "pivot/log.hpp"

namespace pivot::cli {

int run_body(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n(" << program << " --help lists the options)\n";
    return kUsageExit;
  } catch (const ConfigError& e) {
    log::error("configuration error: ", e.what());
    return kConfigExit;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return kFatalExit;
  }
}

}  // namespace pivot::cli
