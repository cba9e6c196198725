#include "pivot/dds/input_pump.hpp"

#include <thread>

#include "pivot/log.hpp"

namespace pivot::dds {

InputPump::InputPump(const Participant& p, InputDelivery delivery, std::function<void()> handler)
    : delivery_(delivery), handler_(std::move(handler)), log_name_(log::current_name()), waitset_(p) {}

InputPump::~InputPump() {
  for (dds_entity_t r : listened_) dds_set_listener(r, nullptr);  // waits for a callback in progress
}

void InputPump::attach_entity(dds_entity_t reader) {
  if (delivery_ == InputDelivery::Waitset) {
    waitset_.attach_entity(reader);
    return;
  }
  dds_listener_t* l = dds_create_listener(this);
  dds_lset_data_available(l, &InputPump::on_data);
  const dds_return_t rc = dds_set_listener(reader, l);
  dds_delete_listener(l);  // the reader keeps a copy
  if (rc < 0) throw DdsError("set data-available listener", rc);
  listened_.push_back(reader);
  on_data(reader, this);  // samples that arrived before the listener was set
}

void InputPump::on_data(dds_entity_t, void* self) {
  auto* pump = static_cast<InputPump*>(self);
  std::lock_guard<std::mutex> l(pump->mutex_);
  const log::ScopedThreadName name(pump->log_name_);
  pump->handler_();
}

void InputPump::pump(std::chrono::nanoseconds timeout) {
  if (delivery_ == InputDelivery::Listener) {
    std::this_thread::sleep_for(timeout);
    return;
  }
  if (!waitset_.wait(timeout)) return;
  std::lock_guard<std::mutex> l(mutex_);
  handler_();
}

}  // namespace pivot::dds
