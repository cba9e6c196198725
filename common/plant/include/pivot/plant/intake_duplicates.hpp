#pragma once
// Two intakes of the same JointCommand stream (the plant's own receive thread and its second
// intake, pivot/plant/command_ring.hpp): the copy that arrives second is dropped before the
// arbiter sees it, so each command counts once (its good-answer streak, its agreement).
//
// Behaviour (tests/plant/intake_duplicates_test.cpp):
//   * A writer (its DDS GUID, the same id on both intakes) numbers its commands (JointCommand.seq).
//     A command is a duplicate when the other intake has already passed one of that writer with
//     a sequence number at least as high: the same command, or an older one arriving late.
//   * Commands through the same intake are never dropped here (a writer that repeats a number
//     on one path is judged by the arbiter as before).
//   * At most max_writers are remembered; a new one beyond forgets them all (writers come and
//     go with restarts, each a new GUID), which at worst lets one duplicate per writer through.
#include <cstddef>
#include <cstdint>
#include <map>

namespace pivot {

enum class Intake { Own, Second };

class IntakeDuplicates {
 public:
  explicit IntakeDuplicates(std::size_t max_writers = 64) : max_writers_(max_writers) {}
  // True: pass `seq` of `writer`, arriving through `via`, to the arbiter; false: a duplicate.
  bool pass(std::uint64_t writer, std::uint64_t seq, Intake via) {
    auto it = passed_.find(writer);
    if (it == passed_.end()) {
      if (passed_.size() >= max_writers_) passed_.clear();
      it = passed_.emplace(writer, Passed{}).first;
    }
    Passed& p = it->second;
    const Side& other = via == Intake::Own ? p.second : p.own;
    if (other.any && seq <= other.max) {
      ++duplicates_;
      return false;
    }
    Side& mine = via == Intake::Own ? p.own : p.second;
    if (!mine.any || seq > mine.max) mine.max = seq;
    mine.any = true;
    if (via == Intake::Second) ++second_passed_;
    return true;
  }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t second_passed() const { return second_passed_; }  // commands the second intake delivered first

 private:
  struct Side {
    bool any = false;
    std::uint64_t max = 0;
  };
  struct Passed {
    Side own, second;
  };
  std::size_t max_writers_;
  std::map<std::uint64_t, Passed> passed_;
  std::uint64_t duplicates_ = 0, second_passed_ = 0;
};

}  // namespace pivot
