#include "pivot/dds/recording_playback.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/dds/recording_writers.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/log.hpp"
#include "pivot/tap/mcap.hpp"
#include "pivot/tap/recording_player.hpp"

namespace pivot::tap {

namespace {

mcap::File read_recording(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ConfigError(path + ": " + ec.message());
  if (size > RecordingPlayback::kMaxRecordingBytes) throw ConfigError(path + ": larger than 4 GiB");
  try {
    return mcap::read_file(path);
  } catch (const mcap::Error& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

std::vector<RecordingPlayer::Entry> entries(const mcap::File& f) {
  std::vector<RecordingPlayer::Entry> e;
  e.reserve(f.messages.size());
  for (const auto& m : f.messages) e.push_back({m.log_time, m.channel_id});
  return e;
}

}  // namespace

struct RecordingPlayback::Impl {
  Impl(const dds::Participant& p, const std::string& path)
      : file(read_recording(path)),
        writers(p, file, {"GroundTruth", "RobotState", "ServiceStatus"}, {{"ServiceStatus", {"playback", true, 16}}}),
        player(entries(file), dds::steady_seconds()) {
    if (writers.empty()) throw ConfigError(path + ": no GroundTruth, RobotState or ServiceStatus channel to play");
    // The player sorts its entries by log time, stably, as here: its index -> the file's.
    order.resize(file.messages.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return file.messages[a].log_time < file.messages[b].log_time; });
    for (const auto& [id, ch] : file.channels) {
      if (ch.topic == "GroundTruth") player.set_step_channel(id);
      if (ch.topic == "GroundTruth" || ch.topic == "RobotState") player.set_thinned(id);
    }
    log::info("playing ", path, ": ", file.messages.size(), " messages over ", player.duration_s(), " s",
              file.report.truncated ? " (the recording was cut short)" : "");
    thread = std::thread([this] { loop(); });
  }
  ~Impl() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  void loop() {
    while (!stop && !dds::stop_requested()) {
      std::vector<const mcap::Message*> due;
      {
        std::lock_guard lock(mutex);
        for (const std::size_t i : player.due(dds::steady_seconds())) due.push_back(&file.messages[order[i]]);
      }
      try {
        for (const auto* m : due)
          if (writers.has(m->channel_id)) writers.write(*m);
      } catch (const std::runtime_error& e) {
        if (++write_failures == 1) log::warn("playback: ", e.what());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  mcap::File file;
  RecordingWriters writers;
  RecordingPlayer player;
  std::vector<std::size_t> order;  // player index -> file index
  mutable std::mutex mutex;
  std::atomic<bool> stop{false};
  std::uint64_t write_failures = 0;
  std::thread thread;  // last: started once the rest exists
};

RecordingPlayback::RecordingPlayback(const dds::Participant& p, const std::string& path) : impl_(std::make_unique<Impl>(p, path)) {}
RecordingPlayback::~RecordingPlayback() = default;

std::pair<bool, std::string> RecordingPlayback::control(const std::string& text) {
  std::lock_guard lock(impl_->mutex);
  try {
    impl_->player.control(text, dds::steady_seconds());
  } catch (const std::invalid_argument& e) {
    return {false, e.what()};
  }
  return {true, impl_->player.state_json(dds::steady_seconds())};
}

std::string RecordingPlayback::state() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->player.state_json(dds::steady_seconds());
}

}  // namespace pivot::tap
