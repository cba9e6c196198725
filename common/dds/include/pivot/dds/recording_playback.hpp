#pragma once
// A recording played onto DDS against the clock, with its timeline under control: what the
// bridge runs for `pivot view FILE.mcap`. Its thread writes the recording's GroundTruth,
// RobotState and ServiceStatus (pivot::tap::RecordingWriters; ServiceStatus transient local in
// the partition "playback", as the bridge's status reader asks) as the timeline reaches them
// (pivot::tap::RecordingPlayer, its cases in tests/tap/recording_player_test.cpp): the 1 kHz
// topics thinned to the newest of each 5 ms batch, a step one GroundTruth sample. Written to
// be included from C++17 (the bridge's websocketpp): no MCAP types here.
#include <memory>
#include <string>
#include <utility>

#include "pivot/dds/dds.hpp"

namespace pivot::tap {

class RecordingPlayback {
 public:
  static constexpr unsigned long long kMaxRecordingBytes = 4ull << 30;
  // Reads `path` (at most kMaxRecordingBytes) and starts playing it onto `p`'s domain; throws
  // pivot::ConfigError on a file it cannot play (unreadable, malformed, nothing to play).
  RecordingPlayback(const dds::Participant& p, const std::string& path);
  ~RecordingPlayback();
  RecordingPlayback(const RecordingPlayback&) = delete;
  RecordingPlayback& operator=(const RecordingPlayback&) = delete;

  // "play", "pause", "seek T", "step N", "speed K": {true, the state as JSON} or {false, why not}.
  std::pair<bool, std::string> control(const std::string& text);
  std::string state() const;  // {"position_s":…,"duration_s":…,"speed":…,"paused":…,"at_end":…}

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pivot::tap
