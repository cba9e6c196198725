#include "pivot/dds/command_intake.hpp"

#include "pivot/dds/convert.hpp"
#include "pivot/dds/service.hpp"

namespace pivot::dds {

CommandIntake::CommandIntake(const Participant& p, InputDelivery delivery, std::function<void()> on_arrival,
                             const std::vector<std::string>& partitions)
    : delivery_(delivery),
      topic_(p, &pivot_msg_JointCommand_desc, "JointCommand", qos::stream()),
      reader_(p, topic_, qos::command_stream_reader(1, partitions)),
      pump_(p, delivery, std::move(on_arrival)) {}

void CommandIntake::start() {
  if (delivery_ == InputDelivery::Listener) pump_.attach(reader_);
}

std::optional<JointCommandSample> CommandIntake::take() {
  dds_sample_info_t info;
  const auto m = reader_.take(info);
  if (!m) return std::nullopt;
  ++taken_;
  JointCommandSample c = from_msg(*m);
  if (delivery_ == InputDelivery::Listener) c.received_ns = wall_ns();
  c.writer = partitions_.id(reader_.get(), info.publication_handle);  // the GUID: the same id in the plant and its relay
  c.writer_rank = command_rank(partitions_.of(reader_.get(), info.publication_handle));
  return c;
}

std::optional<std::uint32_t> CommandIntake::writers_changed() {
  if (!writers_.check(reader_.get())) return std::nullopt;
  return writers_.writers();
}

std::uint64_t CommandIntake::rejected() const { return rejected_samples(reader_.get()); }

}  // namespace pivot::dds
