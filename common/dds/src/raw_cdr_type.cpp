#include "pivot/dds/raw_cdr_type.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/q_radmin.h>

#include <cstring>

namespace pivot::tap {
namespace {

struct RawSerdata {
  struct ddsi_serdata c;  // must come first: Cyclone sees only this part
  std::vector<std::uint8_t> bytes;
};

RawSerdata* raw(const struct ddsi_serdata* d) { return reinterpret_cast<RawSerdata*>(const_cast<struct ddsi_serdata*>(d)); }

RawSerdata* new_sample(const struct ddsi_sertype* type, enum ddsi_serdata_kind kind) {
  auto* s = new RawSerdata();
  ddsi_serdata_init(&s->c, type, kind);
  return s;
}

// ---- serdata ops: only what writing and discovery need; samples never become C structs ----
bool eqkey(const struct ddsi_serdata*, const struct ddsi_serdata*) { return true; }  // one instance (see header)
uint32_t get_size(const struct ddsi_serdata* d) { return static_cast<uint32_t>(raw(d)->bytes.size()); }

// A received sample arrives as a chain of fragments of the RTPS messages: concatenate them.
struct ddsi_serdata* from_ser(const struct ddsi_sertype* type, enum ddsi_serdata_kind kind, const struct nn_rdata* frag, size_t size) {
  RawSerdata* s = new_sample(type, kind);
  s->bytes.reserve(size);
  std::uint32_t off = 0;
  for (; frag; frag = frag->nextfrag) {
    if (frag->maxp1 <= off) continue;  // a fragment wholly covered by earlier ones
    const auto* payload = NN_RMSG_PAYLOADOFF(frag->rmsg, NN_RDATA_PAYLOAD_OFF(frag));
    s->bytes.insert(s->bytes.end(), payload + (off - frag->min), payload + (frag->maxp1 - frag->min));
    off = frag->maxp1;
  }
  return &s->c;
}

struct ddsi_serdata* from_ser_iov(const struct ddsi_sertype* type, enum ddsi_serdata_kind kind, ddsrt_msg_iovlen_t niov,
                                  const ddsrt_iovec_t* iov, size_t size) {
  RawSerdata* s = new_sample(type, kind);
  s->bytes.reserve(size);
  for (ddsrt_msg_iovlen_t i = 0; i < niov; ++i) {
    const auto* p = static_cast<const std::uint8_t*>(iov[i].iov_base);
    s->bytes.insert(s->bytes.end(), p, p + iov[i].iov_len);
  }
  return &s->c;
}

struct ddsi_serdata* from_keyhash(const struct ddsi_sertype* type, const struct ddsi_keyhash*) {
  return &new_sample(type, SDK_KEY)->c;
}

struct ddsi_serdata* from_sample(const struct ddsi_sertype*, enum ddsi_serdata_kind, const void*) {
  return nullptr;
}

void to_ser(const struct ddsi_serdata* d, size_t off, size_t sz, void* buf) { std::memcpy(buf, raw(d)->bytes.data() + off, sz); }

struct ddsi_serdata* to_ser_ref(const struct ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref) {
  ref->iov_base = raw(d)->bytes.data() + off;
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  return ddsi_serdata_ref(d);
}

void to_ser_unref(struct ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

bool to_sample(const struct ddsi_serdata*, void*, void**, void*) { return false; }

struct ddsi_serdata* to_untyped(const struct ddsi_serdata* d) {
  RawSerdata* s = new_sample(d->type, SDK_KEY);
  s->c.type = nullptr;
  return &s->c;
}

bool untyped_to_sample(const struct ddsi_sertype*, const struct ddsi_serdata*, void*, void**, void*) { return false; }

void free_sample(struct ddsi_serdata* d) { delete raw(d); }

size_t print(const struct ddsi_sertype*, const struct ddsi_serdata* d, char* buf, size_t size) {
  return static_cast<size_t>(std::snprintf(buf, size, "(%zu serialized bytes)", raw(d)->bytes.size()));
}

void get_keyhash(const struct ddsi_serdata*, struct ddsi_keyhash* buf, bool) { std::memset(buf, 0, sizeof *buf); }

const struct ddsi_serdata_ops kSerdataOps = {eqkey,
                                             get_size,
                                             from_ser,
                                             from_ser_iov,
                                             from_keyhash,
                                             from_sample,
                                             to_ser,
                                             to_ser_ref,
                                             to_ser_unref,
                                             to_sample,
                                             to_untyped,
                                             untyped_to_sample,
                                             free_sample,
                                             print,
                                             get_keyhash
#ifdef DDS_HAS_SHM
                                             ,
                                             nullptr,
                                             nullptr
#endif
};

// ---- sertype ops ----
void free_type(struct ddsi_sertype* t) {
  ddsi_sertype_fini(t);
  delete t;
}
void zero_samples(const struct ddsi_sertype*, void*, size_t) {}
void realloc_samples(void** ptrs, const struct ddsi_sertype*, void*, size_t, size_t count) {
  for (size_t i = 0; i < count; ++i) ptrs[i] = nullptr;
}
void free_samples(const struct ddsi_sertype*, void**, size_t, dds_free_op_t) {}
bool equal(const struct ddsi_sertype* a, const struct ddsi_sertype* b) { return a == b; }
uint32_t hash(const struct ddsi_sertype* t) { return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(t) >> 3); }

const struct ddsi_sertype_ops kSertypeOps = {ddsi_sertype_v0, nullptr, free_type, zero_samples, realloc_samples, free_samples, equal, hash,
                                             nullptr,         nullptr, nullptr,   nullptr,      nullptr,         nullptr};

}  // namespace

struct ddsi_sertype* make_raw_cdr_type(const std::string& type_name, bool keyed) {
  auto* t = new struct ddsi_sertype();
  ddsi_sertype_init(t, type_name.c_str(), &kSertypeOps, &kSerdataOps, !keyed);
  t->allowed_data_representation = DDS_DATA_REPRESENTATION_FLAG_XCDR1 | DDS_DATA_REPRESENTATION_FLAG_XCDR2;
  return t;
}

struct ddsi_serdata* make_raw_cdr_sample(const struct ddsi_sertype* type, const std::vector<std::uint8_t>& bytes, dds_time_t source_time) {
  RawSerdata* s = new_sample(type, SDK_DATA);
  s->bytes = bytes;
  s->c.timestamp.v = source_time;
  return &s->c;
}

const std::vector<std::uint8_t>& raw_cdr_bytes(const struct ddsi_serdata* sample) { return raw(sample)->bytes; }

}  // namespace pivot::tap
