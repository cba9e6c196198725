#include "pivot/tap/recording_player.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace pivot::tap {

RecordingPlayer::RecordingPlayer(std::vector<Entry> entries, double now) : entries_(std::move(entries)) {
  std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.log_time_ns < b.log_time_ns; });
  anchor_t_ = entries_.empty() ? 0 : entries_.front().log_time_ns;
  anchor_now_ = now;
}

std::uint64_t RecordingPlayer::time_at(double now) const {
  if (entries_.empty()) return 0;
  if (paused_) return anchor_t_;
  const double moved = std::max(0.0, now - anchor_now_) * speed_ * 1e9;
  const std::uint64_t end = entries_.back().log_time_ns;
  return moved >= static_cast<double>(end - anchor_t_) ? end : anchor_t_ + static_cast<std::uint64_t>(moved);
}

std::size_t RecordingPlayer::first_after(std::uint64_t t) const {
  return static_cast<std::size_t>(
      std::upper_bound(entries_.begin(), entries_.end(), t, [](std::uint64_t v, const Entry& e) { return v < e.log_time_ns; }) -
      entries_.begin());
}

std::vector<std::size_t> RecordingPlayer::due(double now) {
  std::vector<std::size_t> out;
  if (entries_.empty()) return out;
  const std::uint64_t t = time_at(now);
  const std::size_t end = first_after(t);
  if (state_due_) {  // the state at the position: the newest of each channel up to it
    state_due_ = false;
    std::map<std::uint16_t, std::size_t> newest;
    for (std::size_t i = 0; i < end; ++i) newest[entries_[i].channel] = i;
    for (const auto& [c, i] : newest) out.push_back(i);
    std::sort(out.begin(), out.end());
    next_ = end;
    return out;
  }
  if (paused_) return out;
  std::map<std::uint16_t, std::size_t> last_thinned;
  for (std::size_t i = next_; i < end; ++i)
    if (thinned_.count(entries_[i].channel))
      last_thinned[entries_[i].channel] = i;
    else
      out.push_back(i);
  for (const auto& [c, i] : last_thinned) out.push_back(i);
  std::sort(out.begin(), out.end());
  next_ = end;
  if (next_ == entries_.size()) {  // the end: pause there
    anchor_t_ = entries_.back().log_time_ns;
    anchor_now_ = now;
    paused_ = at_end_ = true;
  }
  return out;
}

void RecordingPlayer::play(double now) {
  if (entries_.empty()) return;
  if (at_end_) {
    at_end_ = false;
    next_ = 0;
    anchor_t_ = entries_.front().log_time_ns;
  } else {
    anchor_t_ = time_at(now);
  }
  anchor_now_ = now;
  paused_ = false;
}

void RecordingPlayer::pause(double now) {
  anchor_t_ = time_at(now);
  anchor_now_ = now;
  paused_ = true;
}

void RecordingPlayer::set_speed(double k, double now) {
  if (!(k >= kMinSpeed && k <= kMaxSpeed))
    throw std::invalid_argument("speed must be in [" + std::to_string(kMinSpeed) + ", " + std::to_string(kMaxSpeed) + "]");
  anchor_t_ = time_at(now);
  anchor_now_ = now;
  speed_ = k;
}

void RecordingPlayer::jump_to(std::uint64_t t, double now) {
  anchor_t_ = t;
  anchor_now_ = now;
  state_due_ = true;
  at_end_ = false;
}

void RecordingPlayer::seek(double t_s, double now) {
  if (!std::isfinite(t_s)) throw std::invalid_argument("seek needs a finite time");
  if (entries_.empty()) return;
  const double d = std::clamp(t_s, 0.0, duration_s());
  jump_to(entries_.front().log_time_ns + static_cast<std::uint64_t>(std::llround(d * 1e9)), now);
}

void RecordingPlayer::step(int n, double now) {
  if (entries_.empty()) return;
  pause(now);
  std::vector<std::size_t> ticks;
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (step_channel_ < 0 || entries_[i].channel == step_channel_) ticks.push_back(i);
  if (ticks.empty()) return;
  const std::uint64_t t = anchor_t_;
  // The step message at or before the position (-1: none yet), then n of them on.
  long k = -1;
  for (std::size_t j = 0; j < ticks.size() && entries_[ticks[j]].log_time_ns <= t; ++j) k = static_cast<long>(j);
  const long target = std::clamp(k + n, 0L, static_cast<long>(ticks.size()) - 1);
  jump_to(entries_[ticks[static_cast<std::size_t>(target)]].log_time_ns, now);
}

void RecordingPlayer::control(const std::string& text, double now) {
  if (text.size() > 64) throw std::invalid_argument("a playback command is at most 64 characters");
  std::istringstream in(text);
  std::string op;
  in >> op;
  auto number = [&](const char* what) {
    std::string word, rest;
    in >> word;
    if (word.empty()) throw std::invalid_argument(op + " needs " + what);
    if (in >> rest) throw std::invalid_argument("'" + text + "': one number after " + op);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(word, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used != word.size() || !std::isfinite(v)) throw std::invalid_argument("'" + word + "' is not a number (" + what + ")");
    return v;
  };
  auto nothing_more = [&] {
    std::string rest;
    if (in >> rest) throw std::invalid_argument("'" + text + "': " + op + " takes no argument");
  };
  if (op == "play") {
    nothing_more();
    play(now);
  } else if (op == "pause") {
    nothing_more();
    pause(now);
  } else if (op == "seek") {
    seek(number("a time in seconds from the start"), now);
  } else if (op == "step") {
    const double n = number("a whole number of ticks");
    if (n != std::floor(n) || std::abs(n) > 1e6) throw std::invalid_argument("step needs a whole number of ticks, at most 1e6");
    step(static_cast<int>(n), now);
  } else if (op == "speed") {
    set_speed(number("a factor"), now);
  } else {
    throw std::invalid_argument("unknown playback command '" + text.substr(0, 64) + "' (play, pause, seek T, step N, speed K)");
  }
}

double RecordingPlayer::position_s(double now) const {
  return entries_.empty() ? 0 : static_cast<double>(time_at(now) - entries_.front().log_time_ns) * 1e-9;
}

double RecordingPlayer::duration_s() const {
  return entries_.empty() ? 0 : static_cast<double>(entries_.back().log_time_ns - entries_.front().log_time_ns) * 1e-9;
}

std::string RecordingPlayer::state_json(double now) const {
  std::ostringstream o;
  o.precision(6);
  o << std::fixed << "{\"position_s\":" << position_s(now) << ",\"duration_s\":" << duration_s() << ",\"speed\":" << speed_
    << ",\"paused\":" << (paused_ ? "true" : "false") << ",\"at_end\":" << (at_end_ ? "true" : "false") << "}";
  return o.str();
}

}  // namespace pivot::tap
