#pragma once
// A recording's samples written back onto DDS unchanged: one raw-CDR writer per CDR channel of
// an MCAP file, its type named, keyed, reliable or not and exclusive or not as the channel's
// metadata recorded it, its data representation that of the recorded samples. `pivot tap
// replay` writes a recording onto a domain with it; the bridge's playback (pivot view
// FILE.mcap) onto its own isolated domain, where its readers decode them as they would live.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pivot/dds/dds.hpp"
#include "pivot/tap/mcap.hpp"

namespace pivot::tap {

class RecordingWriters {
 public:
  // What a recording does not keep, given per topic by the caller: the partition its writer
  // writes in (default: the default partition) and whether it keeps its last samples for late
  // readers (transient local, the last `depth`; a reader asking for that durability matches
  // nothing less).
  struct TopicQos {
    std::string partition;
    bool transient_local = false;
    int depth = 16;
  };
  // Writers on `p` for the channels of `f` (only those named in `topics`, if any); channels
  // that are not CDR are skipped, each named in skipped().
  RecordingWriters(const dds::Participant& p, const mcap::File& f, const std::vector<std::string>& topics = {},
                   const std::map<std::string, TopicQos>& qos = {});
  ~RecordingWriters();
  RecordingWriters(const RecordingWriters&) = delete;
  RecordingWriters& operator=(const RecordingWriters&) = delete;

  bool has(std::uint16_t channel) const { return outs_.count(channel) > 0; }
  bool empty() const { return outs_.empty(); }
  // Writes `m` (its channel must have a writer) with its publish time as the source time; throws
  // std::runtime_error if DDS refuses it.
  void write(const mcap::Message& m);
  // Waits up to `seconds` for every writer to have a reader; the topics nobody reads.
  std::vector<std::string> wait_for_readers(double seconds) const;
  void wait_for_acks(double seconds) const;
  const std::vector<std::string>& skipped() const { return skipped_; }
  std::uint64_t written() const { return written_; }

 private:
  struct Out {
    std::string topic;
    dds_entity_t topic_entity = 0, writer = 0;
    struct ddsi_sertype* type = nullptr;
  };
  std::map<std::uint16_t, Out> outs_;
  std::vector<std::string> skipped_;
  std::uint64_t written_ = 0;
};

}  // namespace pivot::tap
