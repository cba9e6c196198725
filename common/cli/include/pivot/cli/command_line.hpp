#pragma once
// The command line of every Pivot program, on CLI11. One rule for what happens after parsing:
//   --help              the help on stdout, exit 0;
//   a bad command line  "PROGRAM: what is wrong" and a pointer to --help on stderr, exit 2
//                       (an unknown flag, a missing value, a value that is not a number, out of
//                       range or not finite).
// Numbers are checked whole: "5x", "nan" and "inf" are refused, never read as 5 or 0.
#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>

namespace pivot::cli {

inline constexpr int kUsageExit = 2;

// Parses argv into `app`. nullopt: go on; otherwise the program returns this exit code now.
std::optional<int> parse(CLI::App& app, int argc, char** argv);
// The same for a word list (tests, programs that forward part of their line).
std::optional<int> parse(CLI::App& app, std::vector<std::string> args);

// A validator of finite numbers for which ok(x) holds; `what` completes "'x' is not ...", `name`
// is the type shown in --help.
CLI::Validator number_check(const std::string& name, std::function<bool(double)> ok, const std::string& what);

// Validators for numeric options.
extern const CLI::Validator Finite;              // a finite number
extern const CLI::Validator NonNegative;         // a finite number >= 0
extern const CLI::Validator Positive;            // a finite number > 0
extern const CLI::Validator PositiveInteger;     // 1, 2, ...
extern const CLI::Validator NonNegativeInteger;  // 0, 1, ...
// A DDS domain id: an integer 0..232.
extern const CLI::Validator DomainId;

}  // namespace pivot::cli
