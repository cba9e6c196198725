#pragma once
// The plant's emergency stop (EStop, pivot estop; docs/hardware.md). Pure: no DDS, time passed in.
//
// Behaviour, case by case (tests/plant/plant_stage_test.cpp, EStopLatch.*):
//   * engage latches: from then on every tick damps, whatever command arrives, late or new.
//   * Only a release undoes it; a release while not engaged, or an engage while engaged, is
//     noted (message) and changes nothing.
//   * Each engage and release is counted and carries a message naming the sender and reason.
#include <cstdint>
#include <string>

namespace pivot {

struct EStopSample {
  std::uint64_t seq = 0;
  bool engage = true;
  std::string reason;
  std::string sender;
};

class EStopLatch {
 public:
  struct Result {
    bool changed = false;
    std::string message;
  };
  Result apply(const EStopSample& s, double now) {
    const std::string who = "'" + (s.sender.empty() ? std::string("?") : s.sender) + "'" + (s.reason.empty() ? "" : " (" + s.reason + ")");
    if (s.engage == engaged_)
      return {false, std::string(s.engage ? "e-stop already engaged; " : "e-stop not engaged; ") + (s.engage ? "engage" : "release") +
                         " from " + who + " changes nothing"};
    engaged_ = s.engage;
    since_ = now;
    reason_ = s.reason;
    if (s.engage)
      ++engages_;
    else
      ++releases_;
    return {true, std::string(s.engage ? "E-STOP ENGAGED by " : "e-stop released by ") + who +
                      (s.engage ? ": damping every joint until a release" : "")};
  }
  bool engaged() const { return engaged_; }
  double since() const { return since_; }
  const std::string& reason() const { return reason_; }
  std::uint64_t engages() const { return engages_; }
  std::uint64_t releases() const { return releases_; }

 private:
  bool engaged_ = false;
  double since_ = 0;
  std::string reason_;
  std::uint64_t engages_ = 0, releases_ = 0;
};

}  // namespace pivot
