// libFuzzer: the body of a POST /playback to the bridge playing a recording (pivot view
// FILE.mcap), against the timeline (pivot::tap::RecordingPlayer::control) of a small recording.
// Anything may be refused with std::invalid_argument; nothing may crash, hang or escape as
// another exception, and after any command the timeline stays within the recording.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "pivot/tap/recording_player.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using pivot::tap::RecordingPlayer;
  std::vector<RecordingPlayer::Entry> entries;
  for (std::uint64_t i = 0; i < 200; ++i) entries.push_back({1000000000ull + i * 1000000ull, static_cast<std::uint16_t>(i % 3)});
  RecordingPlayer p(entries, 0.0);
  p.set_step_channel(0);
  p.set_thinned(1);
  // One command per line, each at a later time of the clock.
  const std::string text(reinterpret_cast<const char*>(data), size);
  double now = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    try {
      p.control(text.substr(start, end - start), now);
    } catch (const std::invalid_argument&) {}
    for (const std::size_t i : p.due(now += 0.01))
      if (i >= p.entries().size()) std::abort();
    const double pos = p.position_s(now);
    if (!(pos >= 0 && pos <= p.duration_s() + 1e-9)) std::abort();
    if (!(p.speed() >= RecordingPlayer::kMinSpeed && p.speed() <= RecordingPlayer::kMaxSpeed)) std::abort();
    start = end + 1;
  }
  return 0;
}
