#include "pivot/dds/topic_publisher.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "pivot/dds/raw_cdr_type.hpp"

namespace pivot::tap {
namespace {

bool accepts(const dds_qos_t* q, dds_data_representation_id_t r) {
  uint32_t n = 0;
  dds_data_representation_id_t* ids = nullptr;
  if (!dds_qget_data_representation(const_cast<dds_qos_t*>(q), &n, &ids) || n == 0) return r == DDS_DATA_REPRESENTATION_XCDR1;
  const bool ok = std::find(ids, ids + n, r) != ids + n;
  dds_free(ids);
  return ok;
}

}  // namespace

TopicPublisher::TopicPublisher(dds_entity_t participant, TypeResolver& types, const std::string& topic, std::chrono::milliseconds timeout,
                               std::int32_t ownership_strength)
    : topic_(topic) {
  const dds_entity_t subs = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  const dds_entity_t pubs = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (subs < 0 || pubs < 0) throw std::runtime_error("cannot read discovery data");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool xcdr1 = true, xcdr2 = true, any_writer_type = false, transient_local = false;
  dds_duration_t deadline_period = DDS_INFINITY, lease = DDS_INFINITY;
  dds_liveliness_kind_t liveliness = DDS_LIVELINESS_AUTOMATIC;
  std::vector<std::string> partitions;
  const dds_typeinfo_t* found_type = nullptr;
  // Discovery a little past the first reader, so every reader already known is counted.
  auto settle = std::chrono::steady_clock::time_point::max();
  while (std::chrono::steady_clock::now() < std::min(deadline, settle)) {
    for (const dds_entity_t reader : {subs, pubs}) {
      void* raw[16] = {};
      dds_sample_info_t info[16];
      // Taken, not read: a read would hand out the same first 16 endpoints every time and never
      // reach the rest of a busy domain.
      const dds_return_t n = dds_take(reader, raw, info, 16, 16);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data || info[i].instance_state != DDS_IST_ALIVE) continue;
        auto* ep = static_cast<dds_builtintopic_endpoint_t*>(raw[i]);
        if (topic_ != ep->topic_name) continue;
        const dds_typeinfo_t* ti = nullptr;
        const bool typed = dds_builtintopic_get_endpoint_type_info(ep, &ti) == 0 && ti;
        if (reader == subs) {
          ++readers_seen_;
          dds_reliability_kind_t rk;
          dds_duration_t block;
          if (dds_qget_reliability(ep->qos, &rk, &block) && rk == DDS_RELIABILITY_RELIABLE) reliable_ = true;
          dds_ownership_kind_t ok;
          if (dds_qget_ownership(ep->qos, &ok) && ok == DDS_OWNERSHIP_EXCLUSIVE) exclusive_ = true;
          dds_durability_kind_t dk;
          if (dds_qget_durability(ep->qos, &dk) && dk != DDS_DURABILITY_VOLATILE) transient_local = true;
          dds_duration_t d;
          if (dds_qget_deadline(ep->qos, &d)) deadline_period = std::min(deadline_period, d);
          dds_liveliness_kind_t lk;
          dds_duration_t l;
          if (dds_qget_liveliness(ep->qos, &lk, &l)) {
            liveliness = std::max(liveliness, lk);
            lease = std::min(lease, l);
          }
          uint32_t np = 0;
          char** ps = nullptr;
          if (dds_qget_partition(ep->qos, &np, &ps)) {
            for (uint32_t k = 0; k < np; ++k) {
              const std::string name = ps[k];  // a reader's wildcard ("*": a tap) names no partition to write in
              if (name.find_first_of("*?") == std::string::npos &&
                  std::find(partitions.begin(), partitions.end(), name) == partitions.end())
                partitions.push_back(name);
              dds_free(ps[k]);
            }
            dds_free(ps);
          }
          xcdr1 = xcdr1 && accepts(ep->qos, DDS_DATA_REPRESENTATION_XCDR1);
          xcdr2 = xcdr2 && accepts(ep->qos, DDS_DATA_REPRESENTATION_XCDR2);
          if (settle == std::chrono::steady_clock::time_point::max())
            settle = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
        } else if (typed) {
          any_writer_type = true;
        }
        if (typed && (!type_ || reader == subs)) {
          type_name_ = ep->type_name;
          type_ = types.resolve(ti);
          found_type = ti;
        }
      }
      if (n > 0) dds_return_loan(reader, raw, n);
    }
    if (type_ && readers_seen_ == 0 && any_writer_type && settle == std::chrono::steady_clock::time_point::max())
      settle = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);  // writers only: wait a little for a reader
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  dds_delete(subs);
  dds_delete(pubs);
  (void)found_type;
  if (!type_)
    throw std::runtime_error("no reader or writer with type information on topic '" + topic_ + "' within " +
                             std::to_string(timeout.count()) + " ms");
  if (!xcdr1 && !xcdr2) throw std::runtime_error("the readers of '" + topic_ + "' accept no common data representation");
  const bool mutable_type = type_->kind == Kind::Struct && type_->extensibility == Extensibility::Mutable;
  version_ = (xcdr1 && !mutable_type) ? 1 : 2;
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliable_ ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (exclusive_) {
    dds_qset_ownership(q, DDS_OWNERSHIP_EXCLUSIVE);
    dds_qset_ownership_strength(q, ownership_strength);
  }
  if (deadline_period != DDS_INFINITY) dds_qset_deadline(q, deadline_period);
  dds_qset_liveliness(q, liveliness, lease);
  if (!partitions.empty()) {
    std::vector<const char*> names;
    for (const auto& p : partitions) names.push_back(p.c_str());
    dds_qset_partition(q, static_cast<uint32_t>(names.size()), names.data());
  }
  const dds_data_representation_id_t repr = version_ == 2 ? DDS_DATA_REPRESENTATION_XCDR2 : DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &repr);
  sertype_ = make_raw_cdr_type(type_name_, has_key(*type_));
  struct ddsi_sertype* st = sertype_;
  topic_entity_ = dds_create_topic_sertype(participant, topic_.c_str(), &st, nullptr, nullptr, nullptr);
  if (topic_entity_ < 0) {
    dds_delete_qos(q);
    throw std::runtime_error("cannot create topic " + topic_ + ": " + dds_strretcode(topic_entity_));
  }
  sertype_ = st;
  writer_ = dds_create_writer(participant, topic_entity_, q, nullptr);
  dds_delete_qos(q);
  if (writer_ < 0) throw std::runtime_error("cannot create a writer on " + topic_ + ": " + dds_strretcode(writer_));
}

TopicPublisher::~TopicPublisher() {
  if (writer_ > 0) dds_delete(writer_);
  if (topic_entity_ > 0) dds_delete(topic_entity_);
}

void TopicPublisher::write(const std::vector<std::uint8_t>& bytes) {
  const dds_return_t rc = dds_writecdr(writer_, make_raw_cdr_sample(sertype_, bytes, dds_time()));
  if (rc < 0) throw std::runtime_error("write on " + topic_ + " failed: " + dds_strretcode(rc));
}

std::uint32_t TopicPublisher::matched_readers() const {
  dds_publication_matched_status_t s{};
  dds_get_publication_matched_status(writer_, &s);
  return s.current_count;
}

bool TopicPublisher::wait_for_acks(std::chrono::milliseconds timeout) const {
  return dds_wait_for_acks(writer_, std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count()) == DDS_RETCODE_OK;
}

}  // namespace pivot::tap
