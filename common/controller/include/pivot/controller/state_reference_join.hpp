#pragma once
// How the MPC pairs a state estimate with the gait reference computed from the same sensor
// sample (both carry its sequence number). Pure: no DDS, time passed in (seconds of any
// monotonic clock).
//
// Behaviour, case by case (tests/controller/state_reference_join_test.cpp):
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
//   * Pairing `PreviousSample` takes the planner off the critical path: a state that continues
//     the step of the state just before it (sequence number +1, same step index) is answered
//     with the reference computed from that previous sample, which the planner had a whole
//     tick to deliver; the first state of a step (or after a gap) waits for its own sample's
//     reference, since the plan of a new step starts from its post-impact state. Which
//     reference a state needs is decided when the state arrives, from the states alone, so a
//     lockstep run stays deterministic. (Measured: the orbit changes, docs/performance.md.)
//   * Pairing `StepStart` takes the planner off the critical path without changing the math:
//     a state is answered with the earliest reference of its own step (step index equal,
//     sequence number at or below its own); the caller evaluates the plan of its own sample
//     from that reference's step start and parameters (pivot::plan_of_sample). A state whose
//     step has no reference yet (its first samples: the planner is still at work) is answered
//     at once with the newest reference of an earlier step (own_step false): the caller takes
//     the step start from the step's first state itself, as the planner does, and the
//     parameters from that reference; no state waits for the planner. References other than the earliest of a step,
//     and those of another step than the last answered state's computed at or before its
//     sample, are dropped at once (a reference of a step still to come is newer): when the step numbering starts again (a restarted
//     estimator), a reference of the old numbering never answers a state of the new one.
#include <cstdint>
#include <iterator>
#include <map>
#include <optional>

namespace pivot {

struct JoinCounters {
  std::uint64_t answered = 0;
  std::uint64_t stale_states = 0;        // at or below the last answered sample
  std::uint64_t superseded = 0;          // overtaken by a newer answerable state
  std::uint64_t timed_out = 0;           // answered without a reference
  std::uint64_t dropped_references = 0;  // beyond max_references
};

enum class ReferencePairing { SameSample, PreviousSample, StepStart };

template <class State, class Reference>
class StateReferenceJoin {
 public:
  struct Pair {
    std::uint64_t seq = 0;
    State state;
    std::optional<Reference> reference;  // empty: timed out
    std::uint64_t reference_seq = 0;     // the sample the reference was computed from
    bool own_step = true;                // StepStart: false when the reference is of an earlier step
  };

  explicit StateReferenceJoin(double reference_timeout_s, ReferencePairing pairing = ReferencePairing::SameSample,
                              std::size_t max_references = 256)
      : timeout_(reference_timeout_s), pairing_(pairing), max_references_(max_references) {}

  // False if the state is stale (at or below the last answered sample). `step`: the state's
  // step index (PreviousSample pairing).
  bool add_state(std::uint64_t seq, const State& s, double now, std::uint32_t step = 0) {
    if (answered_any_ && seq <= last_answered_) {
      ++counters_.stale_states;
      return false;
    }
    const bool continues =
        pairing_ == ReferencePairing::PreviousSample && have_previous_ && seq == previous_seq_ + 1 && step == previous_step_;
    if (!have_previous_ || seq > previous_seq_) {
      previous_seq_ = seq;
      previous_step_ = step;
      have_previous_ = true;
    }
    pending_[seq] = {s, now, continues ? seq - 1 : seq, step};
    return true;
  }

  // `step`: the reference's step index (StepStart pairing).
  void add_reference(std::uint64_t seq, const Reference& r, std::uint32_t step = 0) {
    if (pairing_ == ReferencePairing::StepStart) {
      if (answered_any_ && seq <= last_answered_ && step != last_answered_step_) return;  // a step that is over
      for (const auto& [q, held] : references_)
        if (held.step == step && q <= seq) return;  // the step's earliest is here already
    } else if (answered_any_ && seq < oldest_useful()) {
      return;  // no pending or future state needs it
    }
    references_[seq] = {r, step};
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
      if (reference_for(it->first, it->second) != references_.end() || now - it->second.arrival > timeout_) answer = it;
    if (answer == pending_.end()) return std::nullopt;
    for (auto it = pending_.begin(); it != answer;) {
      ++counters_.superseded;
      it = pending_.erase(it);
    }
    Pair p{answer->first, answer->second.state, std::nullopt, answer->second.needs};
    if (auto r = reference_for(answer->first, answer->second); r != references_.end()) {
      p.reference = r->second.reference;
      p.reference_seq = r->first;
      p.own_step = r->second.step == answer->second.step;
    } else {
      ++counters_.timed_out;
    }
    last_answered_step_ = answer->second.step;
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
    std::uint64_t needs;  // the sequence number of the reference that answers it (not StepStart)
    std::uint32_t step;
  };
  struct Held {
    Reference reference;
    std::uint32_t step;
  };
  using References = std::map<std::uint64_t, Held>;
  typename References::const_iterator reference_for(std::uint64_t seq, const Pending& p) const {
    if (pairing_ != ReferencePairing::StepStart) return references_.find(p.needs);
    auto newest = references_.end();
    for (auto it = references_.begin(); it != references_.end() && it->first <= seq; ++it) {
      if (it->second.step == p.step) return it;
      newest = it;
    }
    return newest;  // an earlier step's newest: its parameters, the step start the caller's own
  }
  // References below this are of no use: the next state continues at most from the last answered sample.
  std::uint64_t oldest_useful() const { return pairing_ == ReferencePairing::PreviousSample ? last_answered_ : last_answered_ + 1; }
  void prune() {
    if (!answered_any_) return;
    while (!pending_.empty() && pending_.begin()->first <= last_answered_) {
      ++counters_.superseded;
      pending_.erase(pending_.begin());
    }
    if (pairing_ == ReferencePairing::StepStart) {
      // ... but the newest of them stays: the parameters for a next step's first states.
      const auto newest_past = [&] {
        auto n = references_.end();
        for (auto it = references_.begin(); it != references_.end() && it->first <= last_answered_; ++it) n = it;
        return n;
      }();
      for (auto it = references_.begin(); it != references_.end();)
        it = it != newest_past && it->second.step != last_answered_step_ && it->first <= last_answered_ ? references_.erase(it)
                                                                                                        : std::next(it);
      return;
    }
    while (!references_.empty() && references_.begin()->first < oldest_useful()) references_.erase(references_.begin());
  }

  double timeout_;
  ReferencePairing pairing_;
  std::size_t max_references_;
  std::uint64_t previous_seq_ = 0;
  std::uint32_t previous_step_ = 0;
  bool have_previous_ = false;
  std::map<std::uint64_t, Pending> pending_;
  References references_;
  std::uint32_t last_answered_step_ = 0;
  std::uint64_t last_answered_ = 0;
  bool answered_any_ = false;
  JoinCounters counters_;
};

}  // namespace pivot
