#pragma once
// Minimal line logger to stderr: "2026-12-12T09:00:00.123Z plant WARN message".
#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>

namespace pivot::log {

// The process's name in its log lines ("plant").
inline std::string& service_name() {
  static std::string name = "pivot";
  return name;
}
// A thread's own name, when it is not the process's: the components of one composed process
// (pivot_chain) each log under their service's name, also from the DDS threads that run their
// input handlers (pivot::dds::InputPump). Empty: the process's name.
inline std::string& thread_name() {
  thread_local std::string name;
  return name;
}
inline const std::string& current_name() { return thread_name().empty() ? service_name() : thread_name(); }

// Sets this thread's name for a scope and restores the one before.
class ScopedThreadName {
 public:
  explicit ScopedThreadName(std::string name) : before_(std::exchange(thread_name(), std::move(name))) {}
  ~ScopedThreadName() { thread_name() = std::move(before_); }
  ScopedThreadName(const ScopedThreadName&) = delete;
  ScopedThreadName& operator=(const ScopedThreadName&) = delete;

 private:
  std::string before_;
};

inline void write(const char* level, const std::string& msg) {
  static std::mutex m;
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const int ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &tm);
  std::lock_guard<std::mutex> lock(m);
  std::fprintf(stderr, "%s.%03dZ %s %s %s\n", stamp, ms, current_name().c_str(), level, msg.c_str());
  std::fflush(stderr);
}

template <class... A>
std::string cat(const A&... a) {
  std::ostringstream os;
  (os << ... << a);
  return os.str();
}
template <class... A>
void info(const A&... a) {
  write("INFO", cat(a...));
}
template <class... A>
void warn(const A&... a) {
  write("WARN", cat(a...));
}
template <class... A>
void error(const A&... a) {
  write("ERROR", cat(a...));
}

}  // namespace pivot::log
