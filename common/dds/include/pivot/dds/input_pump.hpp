#pragma once
// How a service's input samples reach its handler: in Cyclone's receive thread through a
// data-available listener (no thread wake-up of its own: about 3x faster per hop at 1 kHz,
// docs/performance.md), or in the service's own loop after a waitset wait. The handler is the
// same either way, and it always runs under the pump's mutex, so the service's loop shares
// state with it through lock().
//
// Rules for the handler (it may run in the receive thread that also delivers other topics):
// take everything available, do bounded work, never block or sleep.
#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "pivot/config/service_section.hpp"
#include "pivot/dds/dds.hpp"

namespace pivot::dds {

class InputPump {
 public:
  InputPump(const Participant& p, InputDelivery delivery, std::function<void()> handler);
  ~InputPump();  // removes the listeners first: no callback runs once it returns
  InputPump(const InputPump&) = delete;
  InputPump& operator=(const InputPump&) = delete;

  template <class T>
  void attach(const Reader<T>& r) {
    attach_entity(r.get());
  }
  // Listener: sleeps up to `timeout` (the handler runs in the receive thread meanwhile).
  // Waitset: waits up to `timeout` for data on any attached reader, then runs the handler.
  void pump(std::chrono::nanoseconds timeout);
  // The service loop's own work on state the handler also touches.
  std::unique_lock<std::mutex> lock() { return std::unique_lock<std::mutex>(mutex_); }
  InputDelivery delivery() const { return delivery_; }

 private:
  void attach_entity(dds_entity_t reader);
  static void on_data(dds_entity_t reader, void* self);

  InputDelivery delivery_;
  std::function<void()> handler_;
  std::string log_name_;  // the constructing thread's: the handler logs under it in any thread
  std::mutex mutex_;
  WaitSet waitset_;
  std::vector<dds_entity_t> listened_;
};

}  // namespace pivot::dds
