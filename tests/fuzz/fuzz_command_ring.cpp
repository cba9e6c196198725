// libFuzzer: the plant's second intake (pivot/plant/command_ring.hpp) reads bytes another
// process wrote. The input is a ring's header counters and its records as that process might
// have left them; taking from it must stay in bounds, end, and give commands whose sender is
// within its bound and whose mode is one of the enum's (Unknown for anything else).
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "pivot/plant/command_ring.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pivot;
  static CommandRing ring = CommandRing::create(8);
  if (size < 16) return 0;
  std::uint64_t head = 0, tail = 0;
  std::memcpy(&head, data, 8);
  std::memcpy(&tail, data + 8, 8);
  data += 16, size -= 16;
  // The records as written by the other side: the fuzz bytes over the ring's 8 slots.
  CommandRecord records[8];
  std::memset(records, 0, sizeof records);
  std::memcpy(records, data, std::min(size, sizeof records));
  for (const CommandRecord& r : records) {
    const JointCommandSample c = from_record(r);
    if (c.sender.size() > CommandRecord::kSenderBytes) std::abort();
    if (static_cast<int>(c.mode) < 0 || c.mode > CommandMode::Unknown) std::abort();
  }
  // Counters the other side may have broken: pop() takes at most what the ring holds, then stops.
  for (int k = 0; k < 8; ++k) ring.push(from_record(records[k]));
  ring.set_counters(head, tail);
  int taken = 0;
  while (ring.pop()) {
    if (++taken > 8) std::abort();  // never more than its capacity from one set of counters
  }
  return 0;
}
