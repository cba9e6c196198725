#include "pivot/dds/recording_writers.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "pivot/dds/raw_cdr_type.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/tap/cdr_decode.hpp"

namespace pivot::tap {

namespace {
bool metadata_is(const mcap::Channel& ch, const char* key, const char* value) {
  const auto it = ch.metadata.find(key);
  return it != ch.metadata.end() && it->second == value;
}
}  // namespace

RecordingWriters::RecordingWriters(const dds::Participant& p, const mcap::File& f, const std::vector<std::string>& topics,
                                   const std::map<std::string, TopicQos>& qos) {
  for (const auto& [id, ch] : f.channels) {
    if (!topics.empty() && std::find(topics.begin(), topics.end(), ch.topic) == topics.end()) continue;
    if (ch.message_encoding != "cdr") {
      skipped_.push_back(ch.topic + " (message encoding " + ch.message_encoding + ", not CDR)");
      continue;
    }
    const auto name = ch.metadata.find("dds.type_name");
    const auto schema = f.schemas.find(ch.schema_id);
    if (name == ch.metadata.end() && schema == f.schemas.end()) {
      skipped_.push_back(ch.topic + " (no type name: neither dds.type_name nor a schema)");
      continue;
    }
    const std::string type_name = name != ch.metadata.end() ? name->second : schema->second.name;
    Out o;
    o.topic = ch.topic;
    struct ddsi_sertype* st = make_raw_cdr_type(type_name, metadata_is(ch, "dds.keyed", "true"));
    o.topic_entity = dds_create_topic_sertype(p.get(), ch.topic.c_str(), &st, nullptr, nullptr, nullptr);
    if (o.topic_entity < 0) throw std::runtime_error("cannot create topic " + ch.topic + ": " + dds_strretcode(o.topic_entity));
    o.type = st;
    // The representation of the recorded samples decides the writer's data representation.
    int version = 1;
    for (const auto& m : f.messages)
      if (m.channel_id == id) {
        version = encapsulation_of(m.data).xcdr_version;
        break;
      }
    dds_qos_t* q = dds_create_qos();
    const bool reliable = ch.metadata.count("dds.reliability") == 0 || metadata_is(ch, "dds.reliability", "reliable");
    dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    if (metadata_is(ch, "dds.ownership", "exclusive")) dds_qset_ownership(q, DDS_OWNERSHIP_EXCLUSIVE);
    if (const auto extra = qos.find(ch.topic); extra != qos.end()) {
      if (!extra->second.partition.empty()) dds_qset_partition1(q, extra->second.partition.c_str());
      if (extra->second.transient_local) {
        dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, extra->second.depth);  // bounded: the history late readers get
      }
    }
    dds_data_representation_id_t repr = version == 2 ? DDS_DATA_REPRESENTATION_XCDR2 : DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(q, 1, &repr);
    o.writer = dds_create_writer(p.get(), o.topic_entity, q, nullptr);
    dds_delete_qos(q);
    if (o.writer < 0) throw std::runtime_error("cannot create a writer on " + ch.topic + ": " + dds_strretcode(o.writer));
    outs_[id] = o;
  }
}

RecordingWriters::~RecordingWriters() {
  for (auto& [id, o] : outs_) dds_delete(o.writer), dds_delete(o.topic_entity);
}

void RecordingWriters::write(const mcap::Message& m) {
  const Out& o = outs_.at(m.channel_id);
  const dds_return_t rc = dds_writecdr(o.writer, make_raw_cdr_sample(o.type, m.data, static_cast<dds_time_t>(m.publish_time)));
  if (rc < 0) throw std::runtime_error("write failed on " + o.topic + ": " + dds_strretcode(rc));
  ++written_;
}

std::vector<std::string> RecordingWriters::wait_for_readers(double seconds) const {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::vector<std::string> unread;
  for (const auto& [id, o] : outs_) {
    dds_publication_matched_status_t s{};
    while (std::chrono::steady_clock::now() < end && !dds::stop_requested()) {
      dds_get_publication_matched_status(o.writer, &s);
      if (s.current_count > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (s.current_count == 0) unread.push_back(o.topic);
  }
  return unread;
}

void RecordingWriters::wait_for_acks(double seconds) const {
  for (const auto& [id, o] : outs_) dds_wait_for_acks(o.writer, static_cast<dds_duration_t>(seconds * 1e9));
}

}  // namespace pivot::tap
