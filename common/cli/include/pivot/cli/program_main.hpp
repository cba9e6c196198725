#pragma once
// The exit codes of every Pivot program, services and tools alike, and the one place that maps
// a program's errors to them:
//   what the body returns (0: done or stopped normally; a program documents its others);
//   2  a bad command line (UsageError, or a CLI11 parse error: pivot/cli/command_line.hpp);
//   3  a configuration error (ConfigError: the file and key named in the log);
//   1  any other error (logged as fatal).
#include <functional>
#include <stdexcept>
#include <string>

namespace pivot::cli {

inline constexpr int kConfigExit = 3;
inline constexpr int kFatalExit = 1;

// A bad command line found after parsing (a combination of flags, a value only the body can
// judge): exits 2 like a parse error.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs `body`, mapping its errors to the exit codes above; `program` names the program in the
// usage message ("pivot_sim").
int run_body(const std::string& program, const std::function<int()>& body);

}  // namespace pivot::cli
