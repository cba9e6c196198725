#pragma once
// What the plant does with the commands it receives: which command drives the joints this
// tick, and when it falls back to damping. Pure: no DDS, time passed in (seconds of any
// monotonic clock), joint velocities passed in.
//
// Behaviour, case by case (tests/plant/command_arbiter_test.cpp):
//   * Before the first command: hold (the plant keeps its initial state and publishes).
//   * A command is refused when
//       - its mode is unknown, a number in it is not finite, a torque is beyond
//         reject_factor x the limit, or its damping gain beyond max_damping_gain (garbage);
//       - it answers a sensor sample from the future (sensor_seq above the newest published);
//       - it answers a sample older than command_timeout_s (a controller that far behind is
//         as good as absent).
//     Every refusal is counted by cause and carries a reason.
//   * Torques beyond the limit but within reject_factor x the limit are accepted (the plant
//     clamps them); the verdict says so.
//   * Watchdog: the owner's newest accepted command answers a sample more than
//     command_timeout_s old (counted in samples at the tick rate, so a plant held up itself
//     does not damp) -> damping, until a fresh one arrives.
//   * Stance switch: a command computed before the last impact is for the other stance leg
//     -> damping until one for the new stance arrives (the joints it drives swapped roles).
//     Unless a standby has answered the new stance with a good command and has given
//     rejoin_samples good answers in a row, though it has not yet proven its agreement with the
//     owner (just restarted, or the lanes' plans apart): its answer drives those ticks instead
//     of damping (a bridge, counted), and the owner keeps its role.
//     Else, if the newest command of the owner (or, without one, of a proven standby) answered
//     one of the last anticipation_samples samples before the impact and carries an anticipated
//     impact answer (impact_torque, [PA eq. 4]), that torque drives the first
//     anticipation_ticks ticks of the stance instead of damping (counted), from the stance's first
//     tick on: one not in hand at that tick is never used (a lane far behind). At the first tick
//     driven by an answer for the new stance after such ticks, the largest difference between
//     the answer and the anticipation is the anticipation error (the largest kept).
//   * Writers (SourceArbitration, source_arbitration.hpp): each JointCommand writer's newest
//     valid command is kept, ranked by the partition it matched in (the caller's writer_rank,
//     bound to identities by DDS Security); an unranked writer is refused, its every sample
//     counted. Each tick the owner's newest command drives the joints. An owner
//     that is late (has not answered the sample due), degraded (answers with damping), sent
//     garbage or answers the previous stance hands the role to a healthy standby that has
//     proven itself (rejoin_samples good answers in a row) at once, in the same tick: a
//     switch, counted, logged with the cause, the time since the old owner's newest good
//     answer and the torque jump against the previous tick (not measured across an impact). A higher-ranked writer coming back is a standby, never a
//     second owner, until the first samples of the next stance, where it takes the role back. The other writers' samples are standby samples (counted, not refused).
//   * Warmth: when a standby answers the sample the owner's newest command answers, the
//     largest difference of their torques is the lanes' divergence (the largest kept, and each
//     standby's newest: at its switch, TickDecision::switch_divergence, the part of the torque
//     jump the lanes' own difference made); within agree_nm it counts towards the standby's agreement, beyond it resets it (a standby takes
//     over only after rejoin_samples agreeing answers in a row).
//   * Redundancy: each tick counts the ready standbys (source_arbitration.hpp: proven, agreeing,
//     answering within command_timeout_s). Once one has been ready, a tick with none is
//     unprotected (counted); the first such tick is a loss of redundancy, the first tick with
//     one again its restoration (both flagged for the log: a repair is complete when the
//     repaired lane is a ready standby again).
//   * Lockstep: the command answering the current sample is used; answers to older samples
//     (re-published while their answer was on the way) are skipped and counted apart, answers
//     to future ones refused; an invalid answer gives damping for that sample.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pivot/model/joint_command.hpp"
#include "pivot/plant/source_arbitration.hpp"

namespace pivot {

struct ArbiterConfig {
  double torque_limit = 250;  // [N m]
  double reject_factor = 4;   // |torque| above reject_factor x limit is garbage
  double command_timeout_s = 0.02;
  double damping_gain = 10;       // the plant's safe damping [N m s/rad]
  double max_damping_gain = 200;  // a commanded gain above this is refused
  double tick_s = 0.001;          // one sensor sample per tick
  ArbitrationConfig ownership;    // which writers may drive the joints, and when a standby takes over
  double agree_nm = 5;            // a standby agrees with the owner when their torques for one sample differ by at most this
  int anticipation_samples =
      5;  // an anticipated impact answer counts if computed from one of this many samples before the impact (0: never)
  int anticipation_ticks = 10;  // and drives at most this many ticks of the new stance
  void validate() const;
};

enum class Refusal { None, BadMode, NonFinite, OutOfRange, DampingGain, Future, Old, Unranked };
const char* refusal_name(Refusal r);

struct CommandVerdict {
  bool accepted = false;
  bool clamped = false;  // accepted, some torque beyond the limit (the plant clamps it)
  Refusal refusal = Refusal::None;
  std::string reason;          // why it was refused or clamped
  bool standby = false;        // from a live writer that is not the owner: ignored, not refused
  bool source_switch = false;  // accepted from another sender than the previous command
  double switch_gap_s = 0;     // time since the previous sender's last accepted command
  std::string previous_sender;
};

// The checks that need no history: mode, finiteness, range, damping gain.
CommandVerdict check_command(const JointCommandSample& c, const ArbiterConfig& config);

enum class TickSource { Hold, Command, Watchdog, StanceSwitch };
const char* tick_source_name(TickSource s);

// How many ticks after a damping ended the answers that arrive still count in its transit
// report (TickDecision::damping_transits_s): a stalled intake hands in its backlog at once.
inline constexpr int kTransitReportTicks = 5;

struct TickDecision {
  TickSource source = TickSource::Hold;
  JointVector torque = JointVector::Zero();  // physical joints; meaningless for Hold
  std::uint64_t sensor_seq = 0;              // the sample the newest accepted command answers (not Hold)
  bool entered_fallback = false;             // Watchdog or StanceSwitch now, a command the tick before
  bool left_fallback = false;                // a command now, Watchdog or StanceSwitch the tick before
  // Once, kTransitReportTicks ticks after a damping ended (or when the next one begins), per
  // sender that answered during it or in those ticks: the longest one of its answers had spent
  // between its sender's stamp and its reception (both wall clocks; unstamped answers are not
  // counted). Every sender's answers held about as long, each computed in time: the plant's
  // intake (its receive thread) or the network stalled, not the senders.
  std::vector<std::pair<std::string, double>> damping_transits_s;
  bool source_switch = false;           // a standby took over this tick
  std::string sender, previous_sender;  // the owner's sender name; at a switch the previous owner's
  LostRole switch_cause = LostRole::None;
  double switch_gap_s = 0;               // at a switch: time since the previous owner's newest good answer
  std::uint64_t switch_gap_samples = 0;  // at a switch: samples published since the one it last answered well
  // At a switch: for how many answers the new owner had been proven (rejoin good and agreeing
  // answers in a row) before it took over; 0: it became eligible at this very tick.
  std::uint64_t switch_proven_answers = 0;
  // At a switch from a late owner: of switch_gap_samples, the samples at which a proven standby
  // had nothing newer than the owner either (every lane behind at once).
  std::uint64_t switch_standbys_as_late = 0;
  double switch_jump = 0;  // at a switch: max |torque - torque of the previous tick| [N m]; -1: not
                           // measured (the previous tick answered the previous stance)
  // At a switch: max |new owner's torque - old owner's| at the newest sample both answered [N m];
  // -1: none in common. Of switch_jump, this much is the lanes' own difference; the rest is what
  // the old owner's next answer would have changed as well (the state moved over the gap).
  double switch_divergence = -1;
  bool stance_bridged = false;  // the owner had no answer for the new stance: a standby's drove this tick
  bool entered_bridge = false;  // the first such tick of an impact
  std::string bridge_sender;
  bool impact_anticipated = false;    // no answer for the new stance: an anticipated impact answer drove this tick
  bool entered_anticipation = false;  // the first such tick of an impact
  std::string anticipation_sender;
  std::uint64_t anticipation_seq = 0;  // the sample the anticipating command answered
  double anticipation_error = -1;      // the first answered tick after anticipated ones: max |answer - anticipated| [N m]
  std::size_t ready_standbys = 0;      // standbys that could take over now
  bool redundancy_lost = false;        // none ready now, one the tick before
  bool redundancy_restored = false;    // one ready now, none the tick before (after a loss)
};

struct ArbiterCounters {
  std::uint64_t accepted = 0;
  std::uint64_t refused = 0;  // all causes
  std::uint64_t refused_old = 0;
  std::uint64_t refused_future = 0;
  std::uint64_t refused_invalid = 0;   // mode, non-finite, range, damping gain
  std::uint64_t refused_unranked = 0;  // samples of writers in no partition the plant obeys
  std::uint64_t standby = 0;           // samples of live writers that are not the owner
  std::uint64_t clamped = 0;
  std::uint64_t watchdog_ticks = 0;
  std::uint64_t stance_ticks = 0;
  std::uint64_t stance_bridge_ticks = 0;    // ticks after an impact driven by a standby's answer for the new stance
  std::uint64_t anticipated_ticks = 0;      // ticks after an impact driven by an anticipated impact answer
  std::uint64_t anticipated_impacts = 0;    // impacts whose first tick an anticipated answer drove
  double max_anticipation_error = 0;        // [N m], anticipated vs the answer that followed
  std::uint64_t command_damping_ticks = 0;  // ticks driven by the owner's own damping or zero command
  std::uint64_t source_switches = 0;
  std::uint64_t lockstep_old = 0;        // lockstep: answers to an already answered, re-published sample (not refused)
  std::uint64_t lockstep_takeovers = 0;  // lockstep: a standby's answer used, the owner's missing at a resend
  std::uint64_t redundancy_losses = 0;   // times no standby was ready any more (after one had been)
  std::uint64_t unprotected_ticks = 0;   // ticks without a ready standby (after one had been)
  double max_switch_jump = 0;            // [N m], over all switches
  double max_switch_divergence = 0;      // [N m], over all switches: TickDecision::switch_divergence
  double max_divergence = 0;             // [N m], standby vs owner on the same sample
};

class CommandArbiter {
 public:
  explicit CommandArbiter(const ArbiterConfig& config);

  // Real time: a command arrived while `newest_seq` is the newest sensor sample published.
  CommandVerdict offer(const JointCommandSample& c, std::uint64_t newest_seq, double now);
  // Real time: the torque of this tick, `newest_seq` the newest sample published (its answer
  // due now). `stance_first_seq`: the first sample of the current stance (after the last impact).
  TickDecision tick(std::uint64_t newest_seq, std::uint64_t stance_first_seq, double now, const JointVector& joint_velocity);

  // Lockstep: a command arrived while the plant waits for the answer to `current_seq`.
  // Answer: use it. Old, Standby: skip. Future, Refused (a writer out of range): refused, skip.
  // Invalid: an invalid answer to this sample (damp this tick).
  enum class Pairing { Answer, Old, Future, Invalid, Standby, Refused };
  Pairing pair(const JointCommandSample& c, std::uint64_t current_seq, double now, CommandVerdict* verdict = nullptr);
  // Lockstep, the owner's answer to `current_seq` missing at a resend: a standby's good answer
  // to it, the standby now the owner (a switch, in `d`); nothing if none has one.
  std::optional<JointCommandSample> lockstep_takeover(std::uint64_t current_seq, std::uint64_t stance_first_seq, double now,
                                                      TickDecision* d = nullptr);
  // The torque a command asks for at these joint velocities.
  JointVector torque_of(const JointCommandSample& c, const JointVector& joint_velocity) const;
  JointVector damping(const JointVector& joint_velocity) const { return -config_.damping_gain * joint_velocity; }

  // Forget the commands (a reset of the simulation): the next tick holds again.
  void reset();
  const ArbiterCounters& counters() const { return counters_; }
  bool has_command() const;
  // Real time: the newest sample is the first of a new stance and no writer (owner or standby)
  // has given a good answer to it yet: the tick would damp (the plant may wait a grace for it).
  bool awaiting_stance_answer(std::uint64_t newest_seq, std::uint64_t stance_first_seq) const;
  // Why no standby took over at `newest` (for the log of a fallback): each standby's newest
  // answer, its health and its good and agreeing answers in a row; "no standby" if none.
  std::string standby_report(std::uint64_t newest, std::uint64_t stance_first) const;
  // The owner's newest answer at `newest` (for the same log): "'mpc' answered N (k behind)", or
  // "no owner". With standby_report it tells a fallback no source could cover (every one stalled)
  // from one a source could have (tests/stack/damping_events.py reads both).
  std::string owner_report(std::uint64_t newest) const;
  std::optional<std::string> owner_name() const;
  bool in_fallback() const { return in_fallback_; }  // the last tick damped (watchdog or stance switch)
  const ArbiterConfig& config() const { return config_; }

 private:
  struct Received {
    JointCommandSample command;
    double at = 0;
  };
  CommandVerdict refuse(CommandVerdict v);
  // Rank range and garbage bookkeeping; false: refused (v filled).
  bool admit(const JointCommandSample& c, CommandVerdict& v);
  // A valid command of c.writer: stored; standby or owner noted in v.
  void keep(const JointCommandSample& c, double now, CommandVerdict& v);
  void report_transits(TickDecision& d);
  // The arbitration's decision at `newest`, applied: switch bookkeeping into d.
  void decide(std::uint64_t newest, std::uint64_t stance_first, double now, std::optional<std::uint64_t> late_samples, TickDecision& d);
  // The anticipated impact answer for the stance that began at stance_first: the owner's, else
  // the freshest of a proven standby's (nullptr: none).
  const Received* anticipation(std::uint64_t newest, std::uint64_t stance_first) const;

  ArbiterConfig config_;
  SourceArbitration<Received> sources_;
  ArbiterCounters counters_;
  bool in_fallback_ = false;
  std::vector<std::pair<std::string, double>> transits_s_;  // TickDecision::damping_transits_s, being collected
  bool collecting_transits_ = false;
  int transit_ticks_left_ = 0;  // after the damping ended
  JointVector last_torque_ = JointVector::Zero();
  bool have_last_torque_ = false;
  std::uint64_t last_torque_seq_ = 0;           // the sample the last tick's command answered
  bool had_standby_ = false;                    // a standby has been ready at least once
  bool in_bridge_ = false;                      // the last tick was a stance bridge
  std::optional<JointVector> anticipated_;      // the last tick's anticipated impact answer (it drove that tick)
  bool protected_ = false;                      // a standby was ready at the last tick
  std::map<std::uint64_t, double> divergence_;  // per standby writer: vs the owner at their newest common sample [N m]
};

}  // namespace pivot
