#pragma once
// Which of several redundant sources of the same answers is in charge: a primary and its hot
// standbys (the JointCommand writers of two controller lanes, docs/operations.md). A source is
// judged by what it answers, never by a heartbeat: a hung process stops answering, a
// half-working one answers late, old samples, garbage or a fallback. Pure: sources are opaque
// ids (DDS publication handles), answers any type, sample numbers and time passed in.
//
// Behaviour, case by case (tests/plant/source_arbitration_test.cpp):
//   * Each source has a rank, its authority, given by the caller from what the transport
//     authenticates (the plant: the DDS partition a writer matched in, pivot/dds/authority.hpp),
//     never from what the source declares. A rank outside [min_rank, max_rank] is unranked:
//     never stored, never in charge.
//   * A good answer is a valid answer that is not a fallback (e.g. not a damping command); a
//     degraded answer is valid but a fallback; garbage is an invalid answer (non-finite, out
//     of range, from the future, far too old). Each source keeps its newest valid answer.
//   * At sample `newest` (the newest one published, its answer due now) a source is healthy
//     when its newest answer is good, answers a sample at most late_samples behind `newest`,
//     and no older than `stance_first` (the current stance's first sample), and nothing but
//     good answers came since.
//   * The first owner is the first source to give a good answer; while all have given only
//     fallback answers, the highest-ranked source with a valid answer (its fallback is obeyed).
//   * The owner keeps its role while healthy within a stance, whatever the others' ranks: a
//     higher-ranked source that comes back (a stopped primary resumed, a restarted one) is a
//     standby, never a second owner. In the first return_samples of a stance (where the plans
//     start anew at the impact, so no torque jump is added) a healthy, proven higher-ranked
//     source that answers the new stance takes the role back (LostRole::Outranked): the
//     primary drives whenever it is live.
//   * An owner that is not healthy hands the role to the highest-ranked eligible standby, the
//     freshest between equal ranks. Eligible: healthy, or late but with a newer answer
//     than a late owner's (both stalled: the fresher one), and with at least rejoin_samples
//     good answers in a row (a source that just failed, or just came back, must prove itself
//     first: an answer more than absent_samples after its previous one starts a new row) and, of the samples both it and an owner answered, the last rejoin_samples in
//     agreement (agree(): the caller compares the answers and notes it for both; a restarted
//     lane that plans another step than the owner's is never handed the robot). With none eligible the owner stays
//     (the caller's watchdog decides).
//   * Each switch says why the owner lost its role (late, degraded, garbage, stance) and how
//     long ago its newest good answer arrived; after a late owner, also for how many of those
//     samples every proven standby was as far behind as the owner (nothing newer to hand over:
//     both stalled at once, a second fault, not a slow switch).
//   * A ready standby is one that could take over now or within `within` samples: not the
//     owner, its newest answer good and at most `within` samples behind, with rejoin_samples
//     good and agreeing answers in a row (ready_standbys(): the redundancy left; 0 means one
//     more fault of the owner is not covered).
//   * A non-owner whose newest answer is more than forget_samples behind is forgotten at the next
//     decision (a killed process's writer; its restart is a new source).
//   * At most max_sources are tracked; a new one beyond evicts the stalest non-owner.
#include <algorithm>
#include <cstdint>
#include <iterator>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace pivot {

struct ArbitrationConfig {
  std::int32_t min_rank = 1;
  std::int32_t max_rank = 2;            // the plant: 2 the primary partition, 1 the standby partition
  std::uint64_t late_samples = 0;       // an owner this many samples behind is still on time
  std::uint64_t rejoin_samples = 20;    // good answers in a row before a standby may take over
  std::uint64_t absent_samples = 20;    // an answer this many samples after the source's previous one starts a new streak
  std::uint64_t forget_samples = 2000;  // a non-owner whose newest answer is this far behind is forgotten (a dead process)
  std::uint64_t return_samples = 20;    // a higher rank takes the role back only this early in a stance
  std::size_t max_sources = 8;
  void validate() const {
    if (min_rank > max_rank) throw std::invalid_argument("min source rank must be <= the max");
    if (rejoin_samples < 1) throw std::invalid_argument("rejoin_samples must be >= 1");
    if (absent_samples < 1) throw std::invalid_argument("absent_samples must be >= 1");
    if (forget_samples <= absent_samples) throw std::invalid_argument("forget_samples must be > absent_samples");
    if (max_sources < 1) throw std::invalid_argument("max_sources must be >= 1");
  }
};

enum class LostRole { None, Late, Degraded, Garbage, Stance, Outranked };
inline const char* lost_role_name(LostRole r) {
  switch (r) {
    case LostRole::None: return "none";
    case LostRole::Late: return "late";
    case LostRole::Degraded: return "degraded";
    case LostRole::Garbage: return "garbage";
    case LostRole::Stance: return "previous stance";
    case LostRole::Outranked: return "outranked (a higher-ranked source is back)";
  }
  return "?";
}

template <class Answer>
class SourceArbitration {
 public:
  using Id = std::uint64_t;
  enum class Role { Owner, Standby, Unranked };
  struct Source {
    std::int32_t rank = 0;
    std::uint64_t seq = 0;  // the sample its newest valid answer answers
    Answer answer{};        // its newest valid answer
    bool has_answer = false;
    bool degraded = false;            // the newest valid answer is a fallback
    bool garbage = false;             // garbage since the newest valid answer
    std::uint64_t good_streak = 0;    // good answers in a row
    std::uint64_t agree_streak = 0;   // answers in a row that agreed with the owner's to the same sample
    double last_good = -1;            // when its newest good answer arrived
    std::uint64_t last_good_seq = 0;  // the sample its newest good answer answers
    double last_seen = -1;
  };
  struct Decision {
    std::optional<Id> owner;
    bool switched = false;
    std::optional<Id> previous;
    LostRole why = LostRole::None;
    double since_previous_good_s = 0;               // time since the previous owner's newest good answer
    std::uint64_t samples_since_previous_good = 0;  // samples published since the one it answered (the plant's time)
    std::uint64_t samples_standbys_as_late = 0;     // of those, samples at which a proven standby had nothing newer than the owner
  };

  explicit SourceArbitration(const ArbitrationConfig& config) : config_(config) { config_.validate(); }

  // A valid answer of `id` to sample `seq`; `degraded`: a fallback answer.
  Role answer(Id id, std::int32_t rank, std::uint64_t seq, const Answer& a, bool degraded, double now) {
    Source* s = admit(id, rank, now);
    if (!s) return Role::Unranked;
    if (s->has_answer && seq > s->seq + config_.absent_samples) s->good_streak = 0, s->agree_streak = 0;  // it was absent
    s->seq = seq;
    s->answer = a;
    s->has_answer = true;
    s->degraded = degraded;
    s->garbage = false;
    if (degraded)
      s->good_streak = 0;
    else
      ++s->good_streak, s->last_good = now, s->last_good_seq = seq;
    if (!owner_ && !degraded) owner_ = id;
    return owner_ == id ? Role::Owner : Role::Standby;
  }
  // An invalid answer of `id`: it loses its role at the next decision.
  Role garbage(Id id, std::int32_t rank, double now) {
    Source* s = admit(id, rank, now);
    if (!s) return Role::Unranked;
    s->garbage = true;
    s->good_streak = 0;
    return owner_ == id ? Role::Owner : Role::Standby;
  }

  // The caller compared `id`'s answer with the owner's to the same sample.
  void agree(Id id, bool agrees) {
    if (const auto it = sources_.find(id); it != sources_.end()) it->second.agree_streak = agrees ? it->second.agree_streak + 1 : 0;
  }

  // Who is in charge at sample `newest`, the current stance having started at `stance_first`;
  // `late_samples` overrides the configured lateness (lockstep: 0).
  Decision decide(std::uint64_t newest, std::uint64_t stance_first, double now, std::optional<std::uint64_t> late_samples = std::nullopt) {
    const std::uint64_t late = late_samples.value_or(config_.late_samples);
    for (auto it = sources_.begin(); it != sources_.end();)
      it = owner_ != it->first && it->second.has_answer && it->second.seq + config_.forget_samples < newest ? sources_.erase(it)
                                                                                                            : std::next(it);
    Decision d;
    if (!owner_) {
      for (const auto& [id, s] : sources_)
        if (s.has_answer && !s.garbage && (!owner_ || s.rank > sources_.at(*owner_).rank)) owner_ = id;
      d.owner = owner_;
      return d;
    }
    const LostRole why = health(sources_.at(*owner_), newest, stance_first, late);
    if (why != LostRole::Late) as_late_samples_ = 0, as_late_at_ = 0;
    if (why != LostRole::None) {
      const Source& o = sources_.at(*owner_);
      const std::uint64_t fresher_than = why == LostRole::Late && o.has_answer ? o.seq : UINT64_MAX;
      if (const auto next = highest_ranked(newest, stance_first, late, /*need_streak*/ true, owner_, fresher_than)) {
        d.switched = true;
        d.previous = owner_;
        d.why = why;
        const Source& old = sources_.at(*owner_);
        d.since_previous_good_s = old.last_good >= 0 ? now - old.last_good : 0;
        d.samples_since_previous_good = old.last_good >= 0 && newest > old.last_good_seq ? newest - old.last_good_seq : 0;
        d.samples_standbys_as_late = as_late_samples_;
        owner_ = next;
        as_late_samples_ = 0, as_late_at_ = 0;
      } else if (why == LostRole::Late && newest != as_late_at_ && proven_standby_not_fresher(fresher_than)) {
        ++as_late_samples_, as_late_at_ = newest;
      }
    } else if (newest < stance_first + config_.return_samples) {  // early in a stance: the primary takes the role back
      const std::int32_t rank = sources_.at(*owner_).rank;
      if (const auto next = highest_ranked(newest, stance_first, late, /*need_streak*/ true, owner_);
          next && sources_.at(*next).rank > rank) {
        d.switched = true;
        d.previous = owner_;
        d.why = LostRole::Outranked;
        owner_ = next;
      }
    }
    d.owner = owner_;
    return d;
  }

  // Why `id` is not healthy at `newest` (None: it is).
  LostRole health(Id id, std::uint64_t newest, std::uint64_t stance_first) const {
    const auto it = sources_.find(id);
    return it == sources_.end() ? LostRole::Late : health(it->second, newest, stance_first, config_.late_samples);
  }
  // The standbys ready to take over at `newest`, answering at most `within` samples behind.
  std::size_t ready_standbys(std::uint64_t newest, std::uint64_t within) const {
    std::size_t n = 0;
    for (const auto& [id, s] : sources_)
      if (owner_ != id && s.has_answer && !s.garbage && !s.degraded && s.seq + within >= newest &&
          s.good_streak >= config_.rejoin_samples && s.agree_streak >= config_.rejoin_samples)
        ++n;
    return n;
  }
  std::optional<Id> owner() const { return owner_; }
  const Source* source(Id id) const {
    const auto it = sources_.find(id);
    return it == sources_.end() ? nullptr : &it->second;
  }
  const std::map<Id, Source>& sources() const { return sources_; }
  // Forget every answer (a reset of the simulation); the owner keeps its role.
  void forget_answers() {
    for (auto& [id, s] : sources_) s.has_answer = false, s.good_streak = 0, s.agree_streak = 0;
  }
  const ArbitrationConfig& config() const { return config_; }

 private:
  LostRole health(const Source& s, std::uint64_t newest, std::uint64_t stance_first, std::uint64_t late) const {
    if (s.garbage) return LostRole::Garbage;
    if (!s.has_answer || s.seq + late < newest) return LostRole::Late;
    if (s.degraded) return LostRole::Degraded;
    if (s.seq < stance_first) return LostRole::Stance;
    return LostRole::None;
  }
  // The highest-ranked healthy source but `except`; a late one qualifies too if its answer is newer
  // than `fresher_than`.
  std::optional<Id> highest_ranked(std::uint64_t newest, std::uint64_t stance_first, std::uint64_t late, bool need_streak,
                                   std::optional<Id> except, std::uint64_t fresher_than = UINT64_MAX) const {
    std::optional<Id> best;
    for (const auto& [id, s] : sources_) {
      if (except == id) continue;
      const LostRole h = health(s, newest, stance_first, late);
      if (h != LostRole::None && !(h == LostRole::Late && s.has_answer && fresher_than != UINT64_MAX && s.seq > fresher_than &&
                                   !s.degraded && s.seq >= stance_first))
        continue;
      if (need_streak && (s.good_streak < config_.rejoin_samples || s.agree_streak < config_.rejoin_samples)) continue;
      const Source* b = best ? &sources_.at(*best) : nullptr;
      if (!b || s.rank > b->rank || (s.rank == b->rank && s.seq > b->seq)) best = id;
    }
    return best;
  }
  // A standby proven to take over whose newest answer is no newer than `seq` (the late owner's).
  bool proven_standby_not_fresher(std::uint64_t seq) const {
    for (const auto& [id, s] : sources_)
      if (owner_ != id && s.has_answer && !s.garbage && !s.degraded && s.seq <= seq && s.good_streak >= config_.rejoin_samples &&
          s.agree_streak >= config_.rejoin_samples)
        return true;
    return false;
  }
  Source* admit(Id id, std::int32_t rank, double now) {
    if (rank < config_.min_rank || rank > config_.max_rank) return nullptr;
    auto it = sources_.find(id);
    if (it == sources_.end()) {
      if (sources_.size() >= config_.max_sources) {
        auto stalest = sources_.end();
        for (auto j = sources_.begin(); j != sources_.end(); ++j)
          if (owner_ != j->first && (stalest == sources_.end() || j->second.last_seen < stalest->second.last_seen)) stalest = j;
        if (stalest == sources_.end()) return nullptr;  // only the owner (max_sources 1)
        sources_.erase(stalest);
      }
      it = sources_.emplace(id, Source{}).first;
    }
    it->second.rank = rank;
    it->second.last_seen = now;
    return &it->second;
  }

  ArbitrationConfig config_;
  std::map<Id, Source> sources_;
  std::optional<Id> owner_;
  std::uint64_t as_late_samples_ = 0;  // while the owner is late: samples a proven standby had nothing newer
  std::uint64_t as_late_at_ = 0;       // the newest sample counted in it
};

}  // namespace pivot
