#pragma once
// Logging a recurring problem without flooding the log or hiding it: the first report of a
// kind goes out, later ones within `period_s` are counted and the count goes out with the
// next report of that kind. Time passed in (seconds of any monotonic clock).
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace pivot::log {

class Throttle {
 public:
  explicit Throttle(double period_s = 1.0) : period_(period_s) {}
  // The number of reports of `kind` suppressed since the last one that went out, if this one
  // should go out now; nothing if it is suppressed (and counted).
  std::optional<std::uint64_t> admit(const std::string& kind, double now) {
    auto [it, fresh] = kinds_.try_emplace(kind);
    Kind& k = it->second;
    if (fresh || now - k.last >= period_) {
      const std::uint64_t suppressed = k.suppressed;
      k.last = now;
      k.suppressed = 0;
      return suppressed;
    }
    ++k.suppressed;
    return std::nullopt;
  }

 private:
  struct Kind {
    double last = 0;
    std::uint64_t suppressed = 0;
  };
  double period_;
  std::map<std::string, Kind> kinds_;
};

}  // namespace pivot::log
