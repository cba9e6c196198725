// pivot_command_relay: the plant's second intake (pivot/plant/command_ring.hpp,
// docs/operations.md "A receive path per core"). The plant starts it, on the core of its
// backup tick; it is not started by hand. It reads JointCommand as the plant does (the lanes'
// partitions it is given, the writer's GUID and authenticated rank from discovery, the reception stamp) in
// its own DDS receive threads on that core, and writes each sample into the shared-memory ring
// the plant passed it. It ends with the plant (PR_SET_PDEATHSIG, and a parent that changed).
#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <mutex>
#include <thread>

#include "pivot/dds/command_intake.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/log.hpp"
#include "pivot/plant/command_ring.hpp"
#include "pivot/realtime/cpu_placement.hpp"

using namespace pivot;

int main(int argc, char** argv) {
  CLI::App app{"The plant's second intake: JointCommand through receive threads on another core, into the plant's ring."};
  int fd = -1, cpu = -1, fifo = 0, domain = 0;
  bool lock_memory = false;
  std::vector<std::string> partitions;
  app.add_option("--ring-fd", fd, "the ring's shared-memory file descriptor (inherited from the plant)")->required();
  app.add_option("--cpu", cpu, "the core of this process and its receive threads (-1: any)");
  app.add_option("--fifo", fifo, "SCHED_FIFO priority of this process and its receive threads (0: the normal scheduler)");
  app.add_option("--domain", domain, "DDS domain (the plant's)")->required();
  app.add_flag("--lock-memory", lock_memory, "mlockall");
  app.add_option("--partition", partitions, "a lane's JointCommand partition to take (primary, standby; repeated; default both)")
      ->check(CLI::IsMember({dds::kPrimaryPartition, dds::kStandbyPartition}));
  CLI11_PARSE(app, argc, argv);
  log::service_name() = "relay";
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  const pid_t parent = getppid();
  dds::install_stop_handlers();
  try {
    CommandRing ring = CommandRing::attach(fd);
    CpuPlacement place;
    if (cpu >= 0) place.cpus = {cpu}, place.receive_cpus = {cpu};
    place.fifo_priority = fifo;
    place.receive_fifo_priority = fifo;
    place.lock_memory = lock_memory;
    dds::place_service(place);
    dds::Participant participant(domain);
    std::mutex push_mutex;  // Cyclone may deliver from more than one receive thread: one producer at a time
    std::uint64_t pushed = 0;
    dds::CommandIntake* intake_ptr = nullptr;
    if (partitions.empty()) partitions = {dds::kPrimaryPartition, dds::kStandbyPartition};
    dds::CommandIntake intake(
        participant, InputDelivery::Listener,
        [&] {
          const std::lock_guard g(push_mutex);
          while (auto c = intake_ptr->take()) pushed += ring.push(*c) ? 1 : 0;
        },
        partitions);
    intake_ptr = &intake;
    intake.start();
    dds::place_receive_threads(place);
    log::info("second intake: JointCommand into the plant's ring (", ring.capacity(), " records) from receive threads on core ",
              cpu >= 0 ? std::to_string(cpu) : std::string("any"));
    HandshakeThreadWatch handshake_thread;  // DDS Security's, made at SCHED_FIFO: back to the normal scheduler
    for (unsigned beat = 0; !dds::stop_requested() && getppid() == parent; ++beat) {
      ring.beat(dds::wall_ns());
      if (!participant.identity().empty() && beat % 25 == 0)
        for (const std::string& line : handshake_thread.check().applied) log::info("placement: ", line);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const auto lock = intake.lock();
    log::info("second intake stopped after ", pushed, " commands (", ring.dropped(), " dropped: the ring was full)");
    return 0;
  } catch (const std::exception& e) {
    log::error("second intake: ", e.what());
    return 1;
  }
}
