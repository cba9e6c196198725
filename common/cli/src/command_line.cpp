#include "pivot/cli/command_line.hpp"

#include <cmath>
#include <iostream>

namespace pivot::cli {
namespace {

// The number in `s`, or nullopt unless the whole string is one.
std::optional<double> whole_number(const std::string& s) {
  std::size_t used = 0;
  try {
    const double d = std::stod(s, &used);
    if (used == s.size()) return d;
  } catch (const std::logic_error&) {}
  return std::nullopt;
}

}  // namespace

CLI::Validator number_check(const std::string& name, std::function<bool(double)> ok, const std::string& what) {
  return CLI::Validator(
      [ok, what](std::string& s) -> std::string {
        const std::optional<double> d = whole_number(s);
        if (!d || !std::isfinite(*d) || !ok(*d)) return "'" + s + "' is not " + what;
        return {};
      },
      name);
}

namespace {

std::optional<int> finish(CLI::App& app, const std::function<void()>& run) {
  try {
    run();
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n(" << app.get_name() << " --help lists the options)\n";
    return kUsageExit;
  }
  return std::nullopt;
}

}  // namespace

const CLI::Validator Finite = number_check(
    "FINITE", [](double) { return true; }, "a finite number");
const CLI::Validator NonNegative = number_check(
    "NONNEGATIVE", [](double d) { return d >= 0; }, "a finite number >= 0");
const CLI::Validator Positive = number_check(
    "POSITIVE", [](double d) { return d > 0; }, "a finite number > 0");
const CLI::Validator PositiveInteger = number_check(
    "INTEGER>0", [](double d) { return d >= 1 && d == std::floor(d) && d < 9.0e15; }, "a whole number >= 1");
const CLI::Validator NonNegativeInteger = number_check(
    "INTEGER>=0", [](double d) { return d >= 0 && d == std::floor(d) && d < 9.0e15; }, "a whole number >= 0");
const CLI::Validator DomainId = number_check(
    "0..232", [](double d) { return d >= 0 && d <= 232 && d == std::floor(d); }, "a DDS domain id (an integer 0..232)");

std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  return finish(app, [&] { app.parse(argc, argv); });
}

std::optional<int> parse(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());  // CLI11 takes the words last-first
  return finish(app, [&] { app.parse(args); });
}

}  // namespace pivot::cli
