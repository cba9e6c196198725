#pragma once
// Discovery side of `pivot tap`: what the built-in topics DCPSPublication and
// DCPSSubscription say about a domain, and a typeless reader on one topic that hands out
// serialized samples (dds_takecdr on a raw-bytes type) with their receive and source time stamps.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pivot/tap/type_model.hpp"
#include "pivot/dds/type_objects.hpp"

namespace pivot::tap {

struct TopicSummary {
  std::string type_name;
  int writers = 0;
  int readers = 0;
  bool type_info = false;  // some writer publishes XTypes type information
};

// Listens to discovery for `duration`; topic name -> summary (built-in topics left out).
std::map<std::string, TopicSummary> survey(dds_entity_t participant, std::chrono::milliseconds duration);

struct RawSample {
  std::vector<std::uint8_t> bytes;  // encapsulation header + body, as on the wire
  std::int64_t receive_ns = 0;      // local wall clock when taken
  std::int64_t source_ns = 0;       // writer's source time stamp
};

// A reader on `topic` whose type is learnt from the first writer that carries type
// information; throws std::runtime_error if none shows up within `timeout`.
class TopicTap {
 public:
  TopicTap(dds_entity_t participant, TypeResolver& types, const std::string& topic, std::chrono::milliseconds timeout, bool keep_all);
  ~TopicTap();
  TopicTap(const TopicTap&) = delete;
  TopicTap& operator=(const TopicTap&) = delete;

  // Takes every sample available now.
  std::vector<RawSample> take();
  dds_entity_t reader() const { return reader_; }
  const std::string& topic() const { return topic_; }
  const std::string& type_name() const { return type_name_; }
  const TypePtr& type() const { return type_; }
  bool reliable() const { return reliable_; }
  bool exclusive() const { return exclusive_; }
  std::uint32_t matched_writers() const;
  // Samples DDS reports lost to this reader (gaps on the wire) and rejected (resource limits).
  std::uint64_t lost() const;

 private:
  std::string topic_, type_name_;
  TypePtr type_;
  dds_entity_t topic_entity_ = 0, reader_ = 0;
  bool reliable_ = false, exclusive_ = false;
};

}  // namespace pivot::tap
