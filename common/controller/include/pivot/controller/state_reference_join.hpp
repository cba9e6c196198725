#pragma once
// How the MPC pairs a state estimate with the gait reference computed from the same sensor
// sample (both carry its sequence number). Pure: no DDS, time passed in (seconds of any
// monotonic clock).
//
// Behaviour, case by case (tests/controller_join_test.cpp):
//   * Before any state: next() gives nothing; references are kept (a reference may arrive
//     before its state: the planner can be faster than the MPC's own RobotState delivery).
//   * A state whose reference is here is answered with it.
//   * A state whose reference has not come within `reference_timeout_s` is answered without
//     one (the caller sends a safe damping command).
//   * Only the newest answerable state is answered. Older pending states are superseded:
//     a command for them would reach the plant after the one for a newer sample, so they are
//     dropped and counted, never answered late.
//   * A state at or below the last answered sequence number is stale: refused and counted.
//   * References for answered samples are dropped; at most `max_references` are kept.
#include <cstdint>
#include <map>
#include <optional>

namespace pivot {

struct JoinCounters {
  std::uint64_t answered = 0;
  std::uint64_t stale_states = 0;     // at or below the last answered sample
  std::uint64_t superseded = 0;       // overtaken by a newer answerable state
  std::uint64_t timed_out = 0;        // answered without a reference
  std::uint64_t dropped_references = 0;  // beyond max_references
};

template <class State, class Reference> class StateReferenceJoin {
 public:
  struct Pair {
    std::uint64_t seq = 0;
    State state;
    std::optional<Reference> reference;  // empty: timed out
  };

  explicit StateReferenceJoin(double reference_timeout_s, std::size_t max_references = 256)
      : timeout_(reference_timeout_s), max_references_(max_references) {}

  // False if the state is stale (at or below the last answered sample).
  bool add_state(std::uint64_t seq, const State& s, double now) {
    if (answered_any_ && seq <= last_answered_) {
      ++counters_.stale_states;
      return false;
    }
    pending_[seq] = {s, now};
    return true;
  }

  void add_reference(std::uint64_t seq, const Reference& r) {
    if (answered_any_ && seq <= last_answered_) return;  // its state was answered already
    references_[seq] = r;
    while (references_.size() > max_references_) {
      references_.erase(references_.begin());
      ++counters_.dropped_references;
    }
  }

  // A sample answered outside the join (e.g. an invalid state damped at once): later states
  // must be newer.
  void mark_answered(std::uint64_t seq) {
    if (!answered_any_ || seq > last_answered_) last_answered_ = seq;
    answered_any_ = true;
    prune();
  }

  // The newest pending state whose reference is here or overdue, paired with it.
  std::optional<Pair> next(double now) {
    prune();
    auto answer = pending_.end();
    for (auto it = pending_.begin(); it != pending_.end(); ++it)
      if (references_.count(it->first) || now - it->second.arrival > timeout_) answer = it;
    if (answer == pending_.end()) return std::nullopt;
    for (auto it = pending_.begin(); it != answer;) {
      ++counters_.superseded;
      it = pending_.erase(it);
    }
    Pair p{answer->first, answer->second.state, std::nullopt};
    if (auto r = references_.find(p.seq); r != references_.end()) p.reference = r->second;
    else ++counters_.timed_out;
    pending_.erase(answer);
    ++counters_.answered;
    mark_answered(p.seq);
    return p;
  }

  const JoinCounters& counters() const { return counters_; }
  std::size_t pending_states() const { return pending_.size(); }
  std::size_t pending_references() const { return references_.size(); }

 private:
  struct Pending {
    State state;
    double arrival;
  };
  void prune() {
    if (!answered_any_) return;
    while (!pending_.empty() && pending_.begin()->first <= last_answered_) {
      ++counters_.superseded;
      pending_.erase(pending_.begin());
    }
    while (!references_.empty() && references_.begin()->first <= last_answered_) references_.erase(references_.begin());
  }

  double timeout_;
  std::size_t max_references_;
  std::map<std::uint64_t, Pending> pending_;
  std::map<std::uint64_t, Reference> references_;
  std::uint64_t last_answered_ = 0;
  bool answered_any_ = false;
  JoinCounters counters_;
};

}  // namespace pivot
