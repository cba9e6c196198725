#pragma once
// `pivot tap pub`'s writer: on any topic, with the type and the QoS learnt from discovery. The
// type comes from an endpoint's XTypes type information (a reader's if there is one, since a
// command topic often has no writer); the writer's QoS is chosen so every reader discovered
// matches it: reliable if any reader is, the readers' ownership kind, durability, partitions,
// deadline and liveliness, and a data representation all of them accept.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "pivot/tap/type_model.hpp"
#include "pivot/dds/type_objects.hpp"

namespace pivot::tap {

class TopicPublisher {
 public:
  // Throws std::runtime_error if no endpoint with type information shows up within `timeout`.
  TopicPublisher(dds_entity_t participant, TypeResolver& types, const std::string& topic, std::chrono::milliseconds timeout,
                 std::int32_t ownership_strength);
  ~TopicPublisher();
  TopicPublisher(const TopicPublisher&) = delete;
  TopicPublisher& operator=(const TopicPublisher&) = delete;

  // One serialized sample (encapsulation header included, in xcdr_version()).
  void write(const std::vector<std::uint8_t>& bytes);
  std::uint32_t matched_readers() const;
  // Waits until every sample written is acknowledged by the reliable readers (or the timeout).
  bool wait_for_acks(std::chrono::milliseconds timeout) const;

  const std::string& type_name() const { return type_name_; }
  const TypePtr& type() const { return type_; }
  int xcdr_version() const { return version_; }
  bool reliable() const { return reliable_; }
  bool exclusive() const { return exclusive_; }
  int readers_seen() const { return readers_seen_; }

 private:
  std::string topic_, type_name_;
  TypePtr type_;
  struct ddsi_sertype* sertype_ = nullptr;
  dds_entity_t topic_entity_ = 0, writer_ = 0;
  int version_ = 1, readers_seen_ = 0;
  bool reliable_ = false, exclusive_ = false;
};

}  // namespace pivot::tap
