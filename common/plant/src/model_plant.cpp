#include "pivot/plant/model_plant.hpp"

#include <stdexcept>

#include <algorithm>
#include <cmath>

#include "pivot/model/impact_map.hpp"
#include "pivot/plant/ode_plant.hpp"

namespace pivot {

ModelPlant::ModelPlant(const BipedModel& model, const PlantConfig& config) : Plant(model, config) {
  if (config.contact != ContactModel::Pinned)
    throw std::invalid_argument("the model plant is the paper's hybrid model: its stance foot is pinned (contact: pinned, or engine: ode)");
  reset(StanceFrame{}, Eigen::VectorXd::Zero(kNumQ), Eigen::VectorXd::Zero(kNumQ));
}

void ModelPlant::reset(const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  q_ = q;
  qd_ = qd;
  frame_ = frame;
  reset_common(frame, bodies());
}

Eigen::VectorXd ModelPlant::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointVector& u) const {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(kNumQ);
  tau.tail(kNumActuated) = u;
  // An external push at a link's COM: generalized force J^T F.
  for (int l = 0; l < kNumLinks; ++l) {
    const Eigen::Vector3d f = push_force(l);
    if (f.squaredNorm() == 0) continue;
    int canonical = 0;
    for (int c = 0; c < kNumLinks; ++c)
      if (physical_link(c, frame_.stance) == l) canonical = c;
    const ChainPose<double> p = model_.pose<double>(q);
    const std::size_t j = BipedModel::kLinkJoint[canonical];
    const auto J = chain_jacobian<double>(model_.pinned_chain(), p, j, p.com[j]);
    tau += J.topRows<3>().transpose() * frame_.vector_from_world(f);
  }
  const ChainPose<double> p = model_.pose<double>(q);
  const Eigen::MatrixXd M = chain_mass_matrix<double>(model_.pinned_chain(), p);
  const Eigen::VectorXd h =
      chain_inverse_dynamics<double>(model_.pinned_chain(), p, qd, Eigen::VectorXd::Zero(kNumQ), model_.params().gravity);
  return M.ldlt().solve(tau - h);
}

void ModelPlant::integrate(double h, const JointVector& u) {
  const int n = std::max(1, static_cast<int>(std::ceil(h / 5e-4 - 1e-9)));
  const double dt = h / n;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd k1v = acceleration(q_, qd_, u), k1x = qd_;
    const Eigen::VectorXd k2v = acceleration(q_ + 0.5 * dt * k1x, qd_ + 0.5 * dt * k1v, u), k2x = qd_ + 0.5 * dt * k1v;
    const Eigen::VectorXd k3v = acceleration(q_ + 0.5 * dt * k2x, qd_ + 0.5 * dt * k2v, u), k3x = qd_ + 0.5 * dt * k2v;
    const Eigen::VectorXd k4v = acceleration(q_ + dt * k3x, qd_ + dt * k3v, u), k4x = qd_ + dt * k3v;
    q_ += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    qd_ += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
}

StepEvents ModelPlant::step(const JointVector& physical_torque, double dt) {
  StepEvents ev;
  if (fallen()) {
    ev.fell = true;
    return ev;
  }
  clamp_torque(physical_torque, ev);
  const JointVector u = actuated_from_physical(applied_torque_, frame_.stance);
  const Eigen::VectorXd q0 = q_, qd0 = qd_;
  const RobotBodies before = bodies();
  integrate(dt, u);
  double z1 = 0;
  if (impact_condition(bodies(), &z1)) {
    // The instant the swing foot reaches z = 0 (secant on the step length from the saved
    // state), then the impact map and relabeling; the tick ends there.
    const double z0 = foot_position(model_, before, other(frame_.stance)).z();
    double lo = 0, hi = dt, zlo = z0, zhi = z1, h = dt;
    for (int it = 0; it < 20 && zlo - zhi > 1e-12; ++it) {
      h = std::clamp(lo + (hi - lo) * zlo / (zlo - zhi), lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo));
      q_ = q0;
      qd_ = qd0;
      integrate(h, u);
      const double z = foot_position(model_, bodies(), other(frame_.stance)).z();
      if (std::abs(z) < 1e-10) break;
      if (z > 0) {
        lo = h;
        zlo = z;
      } else {
        hi = h;
        zhi = z;
      }
    }
    last_impact_.frame_minus = frame_;
    last_impact_.minus = {q_, qd_};
    last_impact_.bodies_minus = bodies();
    const ImpactResult r = impact(model_, frame_, q_, qd_);
    frame_ = r.frame;
    q_ = r.q;
    qd_ = r.qd;
    impact_impulse_ = r.impulse;
    last_impact_.frame_plus = frame_;
    last_impact_.plus = {q_, qd_};
    last_impact_.bodies_plus = bodies();
    ++step_index_;
    swing_max_height_ = foot_position(model_, last_impact_.bodies_plus, other(frame_.stance)).z();
    last_impact_.time = time_ + h;
    ev.impact = true;
    dt = h;
  }
  const Eigen::VectorXd qdd = acceleration(q_, qd_, actuated_from_physical(applied_torque_, frame_.stance));
  pivot_force_ = frame_.vector_to_world(model_.pivot_force<double>(q_, qd_, qdd));
  torso_accel_ = (bodies()[kPhysTorso].v - before[kPhysTorso].v) / dt;
  advance_push(dt);
  time_ += dt;
  check_fall(ev);
  return ev;
}

std::unique_ptr<Plant> make_plant(PlantEngine engine, const BipedModel& model, const PlantConfig& config) {
  if (engine == PlantEngine::Model) {  // the paper's hybrid model: pinned whatever plant.yaml's (ODE's) contact
    PlantConfig pinned = config;
    pinned.contact = ContactModel::Pinned;
    return std::make_unique<ModelPlant>(model, pinned);
  }
  return std::make_unique<OdePlant>(model, config);
}

}  // namespace pivot
