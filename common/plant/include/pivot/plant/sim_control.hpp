#pragma once
// What a simulated plant does with a SimControl command (reset, pause, resume, push, clock
// mode). Pure: no DDS; acts on the Plant it is given.
//
// Behaviour, case by case (tests/plant/plant_stage_test.cpp):
//   * reset: to the named initial state, or the current one if no name is given; an unknown
//     name is refused and the state kept.
//   * pause / resume: paused() tells the service to stop stepping.
//   * push: a force at a body's COM for a duration; refused if not finite, longer than
//     max_push_duration_s, stronger than max_push_force_n, of an impulse |F| T above
//     max_push_impulse_ns, or on an unknown body.
//   * clock mode: realtime or lockstep; an unknown mode is refused.
//   * an unknown command is refused. Every refusal is counted and carries a message.
#include <cstdint>
#include <optional>
#include <string>

#include "pivot/model/named_state.hpp"
#include "pivot/plant/plant.hpp"

namespace pivot {

enum class SimCommand { Reset, Pause, Resume, Push, SetClock, Unknown };

struct SimControlSample {
  std::uint64_t seq = 0;
  SimCommand command = SimCommand::Unknown;
  int raw_command = 0;
  std::string initial_state;                             // Reset ("" = the current one)
  Eigen::Vector3d push_force = Eigen::Vector3d::Zero();  // world frame [N]
  double push_duration = 0;                              // [s]
  int push_body = 0;                                     // PhysicalLink
  std::optional<bool> lockstep;                          // SetClock: true lockstep, false realtime, none: unknown mode
};

struct SimControlConfig {
  int max_per_tick = 8;  // SimControl samples handled per physics tick
  double max_push_duration_s = 10;
  double max_push_force_n = 5000;
  double max_push_impulse_ns = 200;  // |F| x duration: the push envelope is ~40 N s; 200 N s stops a 68 kg robot at 3 m/s
};

struct SimControlResult {
  bool rejected = false;
  bool reset = false;            // the plant was reset
  std::optional<bool> lockstep;  // the clock mode to switch to
  std::string message;           // what was done or why it was refused
};

class SimControlHandler {
 public:
  SimControlHandler(Plant& plant, InitialStates states, const SimControlConfig& config);
  SimControlResult apply(const SimControlSample& c);
  SimControlResult reset(const std::string& name);
  bool paused() const { return paused_; }
  const std::string& current_state() const { return current_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  SimControlResult refuse(const std::string& why);
  Plant& plant_;
  InitialStates states_;
  SimControlConfig config_;
  std::string current_;
  bool paused_ = false;
  std::uint64_t rejected_ = 0;
};

}  // namespace pivot
