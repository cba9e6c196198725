#include "pivot/plant/command_ring.hpp"

#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <new>
#include <stdexcept>

namespace pivot {

CommandRecord to_record(const JointCommandSample& c) {
  CommandRecord r{};
  r.seq = c.seq, r.sensor_seq = c.sensor_seq, r.writer = c.writer;
  r.stamp_ns = c.stamp_ns, r.received_ns = c.received_ns;
  r.mode = static_cast<std::int32_t>(c.mode), r.raw_mode = c.raw_mode, r.writer_rank = c.writer_rank;
  for (int j = 0; j < kNumActuated; ++j) r.torque[j] = c.torque[j];
  r.has_impact = c.impact_torque ? 1 : 0;
  if (c.impact_torque)
    for (int j = 0; j < kNumActuated; ++j) r.impact_torque[j] = (*c.impact_torque)[j];
  r.damping_gain = c.damping_gain;
  std::memcpy(r.sender, c.sender.data(), std::min(c.sender.size(), CommandRecord::kSenderBytes - 1));
  return r;
}

JointCommandSample from_record(const CommandRecord& r) {
  JointCommandSample c;
  c.seq = r.seq, c.sensor_seq = r.sensor_seq, c.writer = r.writer;
  c.stamp_ns = r.stamp_ns, c.received_ns = r.received_ns;
  c.mode =
      r.mode >= 0 && r.mode <= static_cast<std::int32_t>(CommandMode::Unknown) ? static_cast<CommandMode>(r.mode) : CommandMode::Unknown;
  c.raw_mode = r.raw_mode, c.writer_rank = r.writer_rank;
  for (int j = 0; j < kNumActuated; ++j) c.torque[j] = r.torque[j];
  if (r.has_impact) {
    JointVector t;
    for (int j = 0; j < kNumActuated; ++j) t[j] = r.impact_torque[j];
    c.impact_torque = t;
  }
  c.damping_gain = r.damping_gain;
  c.sender.assign(r.sender, strnlen(r.sender, CommandRecord::kSenderBytes));
  return c;
}

std::size_t CommandRing::bytes_for(std::uint64_t capacity) {
  const std::size_t header = (sizeof(Header) + alignof(CommandRecord) - 1) / alignof(CommandRecord) * alignof(CommandRecord);
  return header + capacity * sizeof(CommandRecord);
}

CommandRing::CommandRing(int fd, void* map, std::size_t bytes, std::uint64_t capacity)
    : fd_(fd), map_(map), bytes_(bytes), capacity_(capacity), header_(static_cast<Header*>(map)) {}

CommandRing::CommandRing(CommandRing&& o) noexcept
    : fd_(o.fd_), map_(o.map_), bytes_(o.bytes_), capacity_(o.capacity_), header_(o.header_) {
  o.fd_ = -1, o.map_ = nullptr, o.header_ = nullptr;
}

CommandRing::~CommandRing() {
  if (map_) munmap(map_, bytes_);
  if (fd_ >= 0) close(fd_);
}

CommandRing CommandRing::create(std::uint64_t capacity) {
  if (capacity < 1 || capacity > kMaxCapacity)
    throw std::invalid_argument("command ring capacity must be in 1.." + std::to_string(kMaxCapacity));
  const int fd = memfd_create("pivot-command-ring", 0);  // inherited by the relay (no MFD_CLOEXEC)
  if (fd < 0) throw std::runtime_error(std::string("command ring: memfd_create: ") + std::strerror(errno));
  const std::size_t bytes = bytes_for(capacity);
  if (ftruncate(fd, static_cast<off_t>(bytes)) != 0) {
    close(fd);
    throw std::runtime_error(std::string("command ring: ftruncate: ") + std::strerror(errno));
  }
  void* map = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (map == MAP_FAILED) {
    close(fd);
    throw std::runtime_error(std::string("command ring: mmap: ") + std::strerror(errno));
  }
  auto* h = new (map) Header{};
  h->capacity = capacity, h->record_bytes = sizeof(CommandRecord);
  h->head.store(0), h->tail.store(0), h->dropped.store(0), h->heartbeat_ns.store(0);
  std::atomic_thread_fence(std::memory_order_release);
  h->magic = kMagic;
  return CommandRing(fd, map, bytes, capacity);
}

CommandRing CommandRing::attach(int fd) {
  struct stat st {};
  if (fstat(fd, &st) != 0) throw std::runtime_error(std::string("command ring: fd ") + std::to_string(fd) + ": " + std::strerror(errno));
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  if (size < sizeof(Header)) throw std::runtime_error("command ring: fd " + std::to_string(fd) + " is too small for a ring");
  void* map = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (map == MAP_FAILED) throw std::runtime_error(std::string("command ring: mmap: ") + std::strerror(errno));
  const auto* h = static_cast<const Header*>(map);
  const bool ok = h->magic == kMagic && h->record_bytes == sizeof(CommandRecord) && h->capacity >= 1 && h->capacity <= kMaxCapacity &&
                  bytes_for(h->capacity) <= size;
  if (!ok) {
    munmap(map, size);
    throw std::runtime_error("command ring: fd " + std::to_string(fd) + " is not a command ring of this build's layout");
  }
  return CommandRing(fd, map, size, h->capacity);
}

CommandRecord* CommandRing::records() const { return reinterpret_cast<CommandRecord*>(static_cast<char*>(map_) + (bytes_for(0))); }

bool CommandRing::push(const JointCommandSample& c) {
  const std::uint64_t head = header_->head.load(std::memory_order_relaxed);
  const std::uint64_t tail = header_->tail.load(std::memory_order_acquire);
  if (head - tail >= capacity_) {
    header_->dropped.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  records()[head % capacity_] = to_record(c);
  header_->head.store(head + 1, std::memory_order_release);
  return true;
}

std::optional<JointCommandSample> CommandRing::pop() {
  const std::uint64_t tail = header_->tail.load(std::memory_order_relaxed);
  const std::uint64_t head = header_->head.load(std::memory_order_acquire);
  if (tail == head) return std::nullopt;
  // A head more than the capacity ahead (a producer that broke the protocol): from the oldest record the ring still holds.
  const std::uint64_t from = head - tail > capacity_ ? head - capacity_ : tail;
  const CommandRecord r = records()[from % capacity_];
  header_->tail.store(from + 1, std::memory_order_release);
  return from_record(r);
}

}  // namespace pivot
