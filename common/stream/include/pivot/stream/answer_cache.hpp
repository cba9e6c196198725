#pragma once
// What a stage of the sensor->command chain does with a sample it sees again. In lockstep the
// plant re-publishes a sample whose command did not come back (lockstep_resend_s): the sample,
// or any answer along the chain, was lost (e.g. written before the next stage's reader had
// matched). Each stage answers a repeat with the answer it gave the first time, unchanged, so
// the chain recovers from a loss at any hop without computing twice (the estimator is stateful;
// a re-published sample's sensor noise is drawn anew). Pure; header-only.
//
// Behaviour (tests/stream/answer_cache_test.cpp):
//   * A sample newer than the last answered one is New: compute, then remember(seq, answer).
//   * The last answered sample again is a Repeat: send last() again.
//   * An older one is Old: drop it.
#include <cstdint>
#include <optional>

namespace pivot {

template <class Answer>
class AnswerCache {
 public:
  enum class Kind { New, Repeat, Old };

  Kind classify(std::uint64_t seq) const {
    if (!last_) return Kind::New;
    if (seq == last_seq_) return Kind::Repeat;
    return seq > last_seq_ ? Kind::New : Kind::Old;
  }
  void remember(std::uint64_t seq, const Answer& a) {
    last_seq_ = seq;
    last_ = a;
  }
  const Answer& last() const { return *last_; }
  std::uint64_t repeats() const { return repeats_; }
  void count_repeat() { ++repeats_; }

 private:
  std::uint64_t last_seq_ = 0;
  std::optional<Answer> last_;
  std::uint64_t repeats_ = 0;
};

}  // namespace pivot
