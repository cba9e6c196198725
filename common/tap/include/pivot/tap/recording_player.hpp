#pragma once
// A recording's timeline: which of its messages are due, against a clock, as the user plays,
// pauses, seeks, steps and speeds it up (pivot view FILE.mcap, docs/tools.md). Pure: messages
// are (log time, channel) pairs in a vector the caller owns; the clock is passed in; no DDS,
// no files.
//
// Behaviour, case by case (tests/tap/recording_player_test.cpp):
//   * The timeline runs from the first message's log time to the last's. It starts playing at
//     the start, at speed 1 (recording seconds per second of the clock).
//   * due(now): the indices of the messages the timeline passed since the previous call, in
//     log-time order (ties in file order). Of a channel marked thinned (set_thinned), only the
//     newest of one call's batch is kept: a 1 kHz topic played fast does not flood the reader,
//     and the view only ever draws the newest; other channels (heartbeats of several writers)
//     keep every message.
//   * pause(): the position stays; due() gives nothing. play(): on from the position. At the end
//     the timeline pauses itself (at_end()); play() there starts again from the start.
//   * set_speed(k): k in [kMinSpeed, kMaxSpeed], else std::invalid_argument; the position is
//     kept across the change.
//   * seek(t) (recording seconds from the start, clamped to the timeline): the position jumps;
//     the next due() gives, per channel, the newest message at or before it (the state there),
//     then plays on from it. Paused stays paused (the state is still given).
//   * step(n): pauses and moves n messages of the step channel (set_step_channel: the ground
//     truth, one per tick) forward (n > 0) or back (n < 0), clamped; the next due() gives that
//     message (and, per other channel, the newest at or before it).
//   * control(text): "play", "pause", "seek T", "step N", "speed K"; anything else, or a bad
//     number, throws std::invalid_argument with the reason (bounded: at most 64 characters).
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace pivot::tap {

class RecordingPlayer {
 public:
  static constexpr double kMinSpeed = 0.05, kMaxSpeed = 20;
  struct Entry {
    std::uint64_t log_time_ns = 0;
    std::uint16_t channel = 0;
  };
  // `entries` in any order (sorted here by log time, stably); `now` the clock's time [s].
  RecordingPlayer(std::vector<Entry> entries, double now);

  void set_thinned(std::uint16_t channel) { thinned_.insert(channel); }
  void set_step_channel(std::uint16_t channel) { step_channel_ = channel; }

  // Indices into entries() due at `now`.
  std::vector<std::size_t> due(double now);

  void play(double now);
  void pause(double now);
  void set_speed(double k, double now);
  void seek(double t_s, double now);
  void step(int n, double now);
  void control(const std::string& text, double now);

  const std::vector<Entry>& entries() const { return entries_; }
  double position_s(double now) const;  // recording seconds from the start
  double duration_s() const;
  double speed() const { return speed_; }
  bool paused() const { return paused_; }
  bool at_end() const { return at_end_; }
  // {"position_s":…,"duration_s":…,"speed":…,"paused":…,"at_end":…}
  std::string state_json(double now) const;

 private:
  std::uint64_t time_at(double now) const;  // the position in log time
  void jump_to(std::uint64_t t, double now);
  std::size_t first_after(std::uint64_t t) const;  // the first entry with log time > t

  std::vector<Entry> entries_;
  std::set<std::uint16_t> thinned_;
  int step_channel_ = -1;
  double speed_ = 1;
  bool paused_ = false, at_end_ = false;
  std::uint64_t anchor_t_ = 0;  // the position at anchor_now_
  double anchor_now_ = 0;
  std::size_t next_ = 0;    // the first entry not yet given
  bool state_due_ = false;  // after a seek or a step: the newest per channel up to the position
};

}  // namespace pivot::tap
