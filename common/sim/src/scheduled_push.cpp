#include "pivot/sim/scheduled_push.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace pivot {

PushSpec parse_push_spec(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string field;
  while (std::getline(in, field, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != field.size() || !std::isfinite(x))
      throw std::invalid_argument("push '" + text + "': '" + field + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != 4) throw std::invalid_argument("push '" + text + "': want STEP,PHASE,DIRECTION_DEG,IMPULSE_NS");
  if (v[0] < 0 || v[0] > 1e6 || v[0] != std::floor(v[0]))
    throw std::invalid_argument("push '" + text + "': STEP must be a whole number of impacts");
  if (v[1] < 0 || v[1] >= 1) throw std::invalid_argument("push '" + text + "': PHASE must be in [0, 1)");
  if (v[3] < 0 || v[3] > 1000) throw std::invalid_argument("push '" + text + "': IMPULSE_NS must be in [0, 1000] N s");
  PushSpec p;
  p.step = static_cast<unsigned>(v[0]);
  p.phase = v[1];
  p.direction_rad = v[2] * std::numbers::pi / 180;
  p.impulse_ns = v[3];
  return p;
}

bool ScheduledPush::poll(Plant& plant, bool impact) {
  if (pushed_) return false;
  if (!started_) {
    started_ = true;
    last_impact_ = plant.time();
  }
  if (impact && impacts_ < push_.step) {
    ++impacts_;
    period_ = plant.time() - last_impact_;
    last_impact_ = plant.time();
  }
  if (impacts_ < push_.step || plant.time() + 0.5 * dt_ < last_impact_ + push_.phase * period_) return false;
  const double heading = plant.frame().heading;
  const Eigen::Vector3d dir(std::cos(heading + push_.direction_rad), std::sin(heading + push_.direction_rad), 0);
  plant.push(push_.body, dir * (push_.impulse_ns / push_.duration_s), push_.duration_s);
  pushed_ = true;
  t_pushed_ = plant.time();
  return true;
}

}  // namespace pivot
