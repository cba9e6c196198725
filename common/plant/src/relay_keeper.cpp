#include "pivot/plant/relay_keeper.hpp"

namespace pivot {

RelayKeeper::Action RelayKeeper::decide(double now, bool running, double heartbeat) {
  if (!running) {
    if (running_) ended(now);  // the caller saw the end before reporting it
    // At once after a relay that ran for restart_s (its lane is unheard until the new one is up);
    // else restart_s after its end, so one that fails at start is not started in a loop.
    const bool lived = ends_ > 0 && ended_at_ - started_at_ >= config_.restart_s;
    return lived || now - ended_at_ >= config_.restart_s ? Action::Start : Action::None;
  }
  if (killing_) return Action::None;  // killed, not yet reaped
  const bool beaten = heartbeat > started_at_;
  bringing_ = beaten && now - heartbeat <= config_.hung_s;
  const bool hung = beaten ? now - heartbeat > config_.hung_s : now - started_at_ > config_.startup_s;
  if (!hung) return Action::None;
  killing_ = true;
  ++hangs_;
  return Action::Kill;
}

void RelayKeeper::started(double now) {
  running_ = true, bringing_ = false, killing_ = false;
  started_at_ = now;
}

void RelayKeeper::ended(double now) {
  if (!running_) return;
  running_ = false, bringing_ = false, killing_ = false;
  ended_at_ = now;
  ++ends_;
}

}  // namespace pivot
