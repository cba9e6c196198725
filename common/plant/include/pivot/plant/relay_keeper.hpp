#pragma once
// When the plant starts its command relay (pivot_command_relay, the second intake) again, and
// when it calls a running one hung. Pure: time passed in (seconds of one clock), the process's
// state and heartbeat passed in; the plant's service does what it says.
//
// Behaviour, case by case (tests/plant/relay_keeper_test.cpp):
//   * A relay that ended (exit or signal) after running for restart_s or longer is started again
//     at once (its lane is heard by no intake until the new one is up); one that ran for less is
//     started again restart_s after its end, not before, so a relay that fails at start is not
//     started in a loop. Each end is counted.
//   * A running relay whose newest heartbeat (CommandRing::beat) is older than hung_s is hung
//     (stopped, or its core taken for that long): it is to be killed; its end then counts as
//     above. A heartbeat from before its start (the previous relay's) is none: a new relay has
//     startup_s to give its first, then the same rule holds.
//   * Until a relay that is running has beaten (and after it is called hung), the lane it
//     brings is heard by no intake: `bringing()` says whether it is.
namespace pivot {

struct RelayKeeperConfig {
  double restart_s = 1.0;  // after an end
  double hung_s = 0.25;    // the relay beats every 20 ms
  double startup_s = 3.0;  // a new relay's DDS participant and reader, before its first beat
};

class RelayKeeper {
 public:
  enum class Action { None, Start, Kill };
  explicit RelayKeeper(const RelayKeeperConfig& config = {}) : config_(config) {}

  // At each check: `running` the process has not ended; `heartbeat` its newest beat (same clock).
  Action decide(double now, bool running, double heartbeat);
  void started(double now);  // the service started one
  void ended(double now);    // the service reaped one
  bool bringing() const { return bringing_; }
  unsigned long ends() const { return ends_; }
  unsigned long hangs() const { return hangs_; }

 private:
  RelayKeeperConfig config_;
  bool running_ = false, bringing_ = false, killing_ = false;
  double started_at_ = 0, ended_at_ = -1e300;
  unsigned long ends_ = 0, hangs_ = 0;
};

}  // namespace pivot
