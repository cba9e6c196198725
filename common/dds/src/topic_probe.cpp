#include "pivot/dds/topic_probe.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include "pivot/dds/raw_cdr_type.hpp"

#include <set>
#include <stdexcept>
#include <thread>

namespace pivot::tap {
namespace {

struct Builtin {
  explicit Builtin(dds_entity_t participant, dds_entity_t topic) : reader(dds_create_reader(participant, topic, nullptr, nullptr)) {
    if (reader < 0) throw std::runtime_error(std::string("cannot read discovery data: ") + dds_strretcode(reader));
  }
  ~Builtin() { dds_delete(reader); }
  dds_entity_t reader;
};

bool builtin_topic(const char* name) { return std::string(name).rfind("DCPS", 0) == 0; }

}  // namespace

std::map<std::string, TopicSummary> survey(dds_entity_t participant, std::chrono::milliseconds duration) {
  Builtin pubs(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION), subs(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION);
  std::this_thread::sleep_for(duration);
  std::map<std::string, TopicSummary> topics;
  for (auto [reader, is_writer] : {std::pair{pubs.reader, true}, std::pair{subs.reader, false}}) {
    for (;;) {
      void* raw[32] = {};
      dds_sample_info_t info[32];
      const dds_return_t n = dds_take(reader, raw, info, 32, 32);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data || info[i].instance_state != DDS_IST_ALIVE) continue;
        auto* ep = static_cast<dds_builtintopic_endpoint_t*>(raw[i]);
        if (builtin_topic(ep->topic_name)) continue;
        auto& s = topics[ep->topic_name];
        s.type_name = ep->type_name;
        const dds_typeinfo_t* ti = nullptr;
        if (is_writer) {
          ++s.writers;
          if (dds_builtintopic_get_endpoint_type_info(ep, &ti) == 0 && ti) s.type_info = true;
        } else {
          ++s.readers;
        }
      }
      dds_return_loan(reader, raw, n);
      if (n < 32) break;
    }
  }
  return topics;
}

TopicTap::TopicTap(dds_entity_t participant, TypeResolver& types, const std::string& topic, std::chrono::milliseconds timeout,
                   bool keep_all)
    : topic_(topic) {
  Builtin pubs(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  dds_qos_t* rq = dds_create_qos();
  bool found = false;
  std::string problem;
  while (!found && std::chrono::steady_clock::now() < deadline) {
    void* raw[16] = {};
    dds_sample_info_t info[16];
    const dds_return_t n = dds_take(pubs.reader, raw, info, 16, 16);
    for (dds_return_t i = 0; i < n && !found; ++i) {
      if (!info[i].valid_data) continue;
      auto* ep = static_cast<dds_builtintopic_endpoint_t*>(raw[i]);
      const dds_typeinfo_t* ti = nullptr;
      if (topic_ != ep->topic_name) continue;
      if (dds_builtintopic_get_endpoint_type_info(ep, &ti) != 0 || !ti) {
        problem = "its writers publish no type information";
        continue;
      }
      type_name_ = ep->type_name;
      type_ = types.resolve(ti);
      // Match the writer: same reliability and ownership kind, every partition; volatile and
      // unbounded liveliness/deadline always match.
      dds_reliability_kind_t rk;
      dds_duration_t block;
      reliable_ = dds_qget_reliability(ep->qos, &rk, &block) && rk == DDS_RELIABILITY_RELIABLE;
      dds_ownership_kind_t ok;
      exclusive_ = dds_qget_ownership(ep->qos, &ok) && ok == DDS_OWNERSHIP_EXCLUSIVE;
      dds_qset_reliability(rq, reliable_ ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
      dds_qset_ownership(rq, exclusive_ ? DDS_OWNERSHIP_EXCLUSIVE : DDS_OWNERSHIP_SHARED);
      // Every partition: a topic's writers may write in several (JointCommand's primary and
      // standby, ServiceStatus's one per service: pivot/dds/authority.hpp).
      const char* any = "*";
      dds_qset_partition(rq, 1, &any);
      found = true;
    }
    if (n > 0) dds_return_loan(pubs.reader, raw, n);
    if (!found) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!found) {
    dds_delete_qos(rq);
    throw std::runtime_error("no writer on topic '" + topic_ + "' within " + std::to_string(timeout.count()) + " ms" +
                             (problem.empty() ? "" : " (" + problem + ")"));
  }
  // Accept both encodings (a reader left to the default would take XCDR1 only).
  const dds_data_representation_id_t reprs[2] = {DDS_DATA_REPRESENTATION_XCDR1, DDS_DATA_REPRESENTATION_XCDR2};
  dds_qset_data_representation(rq, 2, reprs);
  if (keep_all)
    dds_qset_history(rq, DDS_HISTORY_KEEP_ALL, 0);
  else
    dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 256);
  // Read through the raw-bytes type: samples stay as the writer serialized them, and any type
  // works (Cyclone 0.10's dynamic topic descriptors reject e.g. bounded-string keys).
  struct ddsi_sertype* st = make_raw_cdr_type(type_name_, has_key(*type_));
  topic_entity_ = dds_create_topic_sertype(participant, topic_.c_str(), &st, nullptr, nullptr, nullptr);
  if (topic_entity_ < 0) {
    dds_delete_qos(rq);
    throw std::runtime_error("cannot create topic " + topic_ + ": " + dds_strretcode(topic_entity_));
  }
  reader_ = dds_create_reader(participant, topic_entity_, rq, nullptr);
  dds_delete_qos(rq);
  if (reader_ < 0) throw std::runtime_error("cannot create a reader on " + topic_ + ": " + dds_strretcode(reader_));
}

TopicTap::~TopicTap() {
  if (reader_ > 0) dds_delete(reader_);
  if (topic_entity_ > 0) dds_delete(topic_entity_);
}

std::vector<RawSample> TopicTap::take() {
  std::vector<RawSample> out;
  for (;;) {
    struct ddsi_serdata* sd[64];
    dds_sample_info_t info[64];
    const dds_return_t n = dds_takecdr(reader_, sd, 64, info, DDS_ANY_STATE);
    if (n <= 0) break;
    const std::int64_t now = dds_time();
    for (dds_return_t i = 0; i < n; ++i) {
      if (info[i].valid_data) {
        RawSample s;
        s.bytes = raw_cdr_bytes(sd[i]);
        s.receive_ns = now;
        s.source_ns = info[i].source_timestamp;
        out.push_back(std::move(s));
      }
      ddsi_serdata_unref(sd[i]);
    }
    if (n < 64) break;
  }
  return out;
}

std::uint32_t TopicTap::matched_writers() const {
  dds_subscription_matched_status_t s{};
  dds_get_subscription_matched_status(reader_, &s);
  return s.current_count;
}

std::uint64_t TopicTap::lost() const {
  dds_sample_lost_status_t l{};
  dds_sample_rejected_status_t r{};
  dds_get_sample_lost_status(reader_, &l);
  dds_get_sample_rejected_status(reader_, &r);
  return static_cast<std::uint64_t>(l.total_count) + static_cast<std::uint64_t>(r.total_count);
}

}  // namespace pivot::tap
