#include "pivot/plant/ode_plant.hpp"

#include "ode_ground.hpp"

#include <ode/ode.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <random>

namespace pivot {
namespace {

// ODE warns while a universal joint's first axis is set parallel to the other axis's previous
// value; the final axes are perpendicular, so messages during axis setup are dropped.
thread_local bool g_setting_axes = false;
void ode_message(int num, const char* msg, va_list ap) {
  if (g_setting_axes) return;
  char buf[512];
  std::vsnprintf(buf, sizeof buf, msg, ap);
  std::fprintf(stderr, "ODE message %d: %s\n", num, buf);
}

void ode_init_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetMessageHandler(ode_message);
  });
}

void set_universal_axes(dJointID j, const Eigen::Vector3d& a1, const Eigen::Vector3d& a2) {
  g_setting_axes = true;
  dJointSetUniversalAxis1(j, a1.x(), a1.y(), a1.z());
  dJointSetUniversalAxis2(j, a2.x(), a2.y(), a2.z());
  g_setting_axes = false;
}

void set_rotation(dBodyID b, const Eigen::Matrix3d& R) {
  dMatrix3 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[4 * i + j] = R(i, j);
    m[4 * i + 3] = 0;
  }
  dBodySetRotation(b, m);
}
Eigen::Matrix3d rotation(dBodyID b) {
  const dReal* m = dBodyGetRotation(b);
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = m[4 * i + j];
  return R;
}
Eigen::Vector3d vec(const dReal* v) { return {v[0], v[1], v[2]}; }
void add_torque(dBodyID b, const Eigen::Vector3d& t) { dBodyAddTorque(b, t.x(), t.y(), t.z()); }

}  // namespace

// ODE asks every thread that uses it for its per-thread data (collision and stepping caches).
bool OdePlant::prepare_thread() { return dAllocateODEDataForThread(dAllocateMaskAll) != 0; }

struct OdePlant::Impl {
  dWorldID world = nullptr;
  dBodyID body[kNumLinks] = {};
  dJointID hip[2] = {};   // universal: torso x (roll), femur y (pitch)
  dJointID knee[2] = {};  // hinge: femur y
  dJointID pivot = nullptr;
  dJointFeedback feedback{};
  // Frictional contact: the ground plane and a sphere per foot ([0] right, [1] left), the
  // contact joints of the current step and what they applied.
  dSpaceID space = nullptr;
  std::unique_ptr<OdeGround> ground;
  dGeomID foot[2] = {};
  double mu[2] = {};  // each foot's friction where it touches (terrain.yaml's patches)
  Eigen::Vector3d normal[2] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()};  // the ground's, where it touches
  dJointGroupID contacts = nullptr;
  dJointFeedback foot_feedback[2] = {};
  bool touching[2] = {};
  ~Impl() { destroy(); }
  void destroy() {
    if (contacts) dJointGroupDestroy(contacts);
    if (space) dSpaceDestroy(space);  // destroys its geoms too
    ground.reset();                   // the height field's data, after its geom
    if (world) dWorldDestroy(world);  // destroys bodies and joints too
    contacts = nullptr;
    space = nullptr;
    foot[0] = foot[1] = nullptr;
    world = nullptr;
    pivot = nullptr;
  }
};

OdePlant::OdePlant(const BipedModel& model, const PlantConfig& config) : Plant(model, config), impl_(std::make_unique<Impl>()) {
  ode_init_once();
  reset(StanceFrame{}, Eigen::VectorXd::Zero(kNumQ), Eigen::VectorXd::Zero(kNumQ));
}

OdePlant::~OdePlant() = default;

void OdePlant::reset(const StanceFrame& frame, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Impl& m = *impl_;
  m.destroy();
  m.world = dWorldCreate();
  const RobotParameters& p = model_.params();
  dWorldSetGravity(m.world, 0, 0, -p.gravity);
  dWorldSetERP(m.world, config_.erp);
  dWorldSetCFM(m.world, config_.cfm);

  // Frictional: the foot sphere is centred on the foot point, so the stance foot rests one
  // radius above the ground (the stance frame's origin stays the foot point).
  StanceFrame placed = frame;
  if (config_.contact == ContactModel::Frictional) placed.origin.z() += config_.foot_radius;
  const RobotBodies bodies = bodies_from_state(model_, placed, q, qd);
  const LinkInertia inertia[kNumLinks] = {p.torso(), p.femur(), p.tibia(), p.femur(), p.tibia()};
  for (int l = 0; l < kNumLinks; ++l) {
    dBodyID b = dBodyCreate(m.world);
    dMass mass;
    const Eigen::Matrix3d& I = inertia[l].inertia;
    dMassSetParameters(&mass, inertia[l].mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    dBodySetMass(b, &mass);
    const BodyState& s = bodies[l];
    dBodySetPosition(b, s.p.x(), s.p.y(), s.p.z());
    set_rotation(b, s.R);
    dBodySetLinearVel(b, s.v.x(), s.v.y(), s.v.z());
    dBodySetAngularVel(b, s.w.x(), s.w.y(), s.w.z());
    m.body[l] = b;
  }
  const BodyState& torso = bodies[kPhysTorso];
  const Eigen::Vector3d mid = torso.p - torso.R * Eigen::Vector3d(0, 0, p.torso_com_height);
  const int femur[2] = {kPhysRightFemur, kPhysLeftFemur}, tibia[2] = {kPhysRightTibia, kPhysLeftTibia};
  for (int leg = 0; leg < 2; ++leg) {
    const double side = leg == 0 ? -1.0 : 1.0;  // right hip at -y of the torso, left at +y
    const Eigen::Vector3d hip = mid + torso.R * Eigen::Vector3d(0, side * p.hip_half_width, 0);
    const BodyState& f = bodies[femur[leg]];
    const Eigen::Vector3d a1 = torso.R.col(0), a2 = f.R.col(1);
    m.hip[leg] = dJointCreateUniversal(m.world, nullptr);
    dJointAttach(m.hip[leg], m.body[kPhysTorso], m.body[femur[leg]]);
    dJointSetUniversalAnchor(m.hip[leg], hip.x(), hip.y(), hip.z());
    set_universal_axes(m.hip[leg], a1, a2);
    const Eigen::Vector3d knee = f.p - f.R * Eigen::Vector3d(0, 0, p.femur_length - p.femur_com);
    m.knee[leg] = dJointCreateHinge(m.world, nullptr);
    dJointAttach(m.knee[leg], m.body[femur[leg]], m.body[tibia[leg]]);
    dJointSetHingeAnchor(m.knee[leg], knee.x(), knee.y(), knee.z());
    dJointSetHingeAxis(m.knee[leg], a2.x(), a2.y(), a2.z());
  }
  reset_common(placed, bodies);
  if (config_.contact == ContactModel::Pinned) {
    attach_pivot(frame.stance);
    return;
  }
  m.space = dSimpleSpaceCreate(nullptr);
  m.ground = std::make_unique<OdeGround>(config_.terrain, m.space);
  m.contacts = dJointGroupCreate(0);
  for (int leg = 0; leg < 2; ++leg) {
    const int tibia = leg == 0 ? kPhysRightTibia : kPhysLeftTibia;
    m.foot[leg] = dCreateSphere(m.space, config_.foot_radius);
    dGeomSetBody(m.foot[leg], m.body[tibia]);
    dGeomSetOffsetPosition(m.foot[leg], 0, 0, -(p.tibia_length - p.tibia_com));  // the foot point, tibia frame
  }
  update_contacts(StepEvents{});
  // Nothing has been stepped yet: the sample published at a reset reports the initial state's
  // stance foot carrying the weight (what the contact gives from the first step on), so an
  // estimator can tell the stance from it.
  FootContact& st = feet_[frame.stance == Leg::Right ? 0 : 1];
  st.contact = true;
  st.force = Eigen::Vector3d(0, 0, model_.total_mass() * p.gravity);
  pivot_force_ = st.force;
}

void OdePlant::attach_pivot(Leg leg) {
  Impl& m = *impl_;
  if (m.pivot) dJointDestroy(m.pivot);
  const RobotBodies b = bodies();
  dBodyID tib = m.body[leg == Leg::Right ? kPhysRightTibia : kPhysLeftTibia];
  const Eigen::Vector3d foot = foot_position(model_, b, leg);
  const Eigen::Vector3d a1 = rotation(tib).col(1);                     // tibia y (q2 axis)
  const Eigen::Vector3d a2 = frame_.yaw() * Eigen::Vector3d::UnitX();  // stance frame x (q1 axis)
  m.pivot = dJointCreateUniversal(m.world, nullptr);
  dJointAttach(m.pivot, tib, nullptr);
  dJointSetUniversalAnchor(m.pivot, foot.x(), foot.y(), foot.z());
  set_universal_axes(m.pivot, a1, a2);
  dJointSetFeedback(m.pivot, &m.feedback);
}

RobotBodies OdePlant::bodies() const {
  RobotBodies out;
  for (int l = 0; l < kNumLinks; ++l) {
    dBodyID b = impl_->body[l];
    out[l].R = rotation(b);
    out[l].p = vec(dBodyGetPosition(b));
    out[l].v = vec(dBodyGetLinearVel(b));
    out[l].w = vec(dBodyGetAngularVel(b));
  }
  return out;
}

StepEvents OdePlant::step(const JointVector& physical_torque, double dt) {
  StepEvents ev;
  if (fallen()) {  // stop driving motion until reset
    ev.fell = true;
    return ev;
  }
  clamp_torque(physical_torque, ev);
  if (config_.contact == ContactModel::Frictional) return frictional_step(dt, ev);
  const RobotBodies before = bodies();
  world_step(dt);
  const RobotBodies after = bodies();
  double z1 = 0;
  if (impact_condition(after, &z1)) {
    RobotBodies at_impact = after;
    double done = dt;
    if (config_.exact_impact_time) {
      // Secant search for the fraction of the tick at which the foot reaches z = 0, re-stepping
      // from the saved state; then the impact, then the rest of the tick.
      const double z0 = foot_position(model_, before, other(frame_.stance)).z();
      double lo = 0, hi = dt, zlo = z0, zhi = z1;
      for (int it = 0; it < 6 && zlo - zhi > 1e-12; ++it) {
        const double h = std::clamp(lo + (hi - lo) * zlo / (zlo - zhi), lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo));
        restore(before);
        world_step(h);
        const double z = foot_position(model_, bodies(), other(frame_.stance)).z();
        if (z > 0) {
          lo = h;
          zlo = z;
        } else {
          hi = h;
          zhi = z;
        }
        done = h;
        if (std::abs(z) < 1e-9) break;
      }
      if (done != hi && done != lo) done = hi;
      if (std::abs(foot_position(model_, bodies(), other(frame_.stance)).z()) > 1e-6) {  // settle on the bracket end below
        restore(before);
        world_step(hi);
        done = hi;
      }
      at_impact = bodies();
    }
    do_impact(at_impact, ev);
    dt = done;  // the tick ends at the impact; the next one starts from the post-impact state
  }
  torso_accel_ = (bodies()[kPhysTorso].v - before[kPhysTorso].v) / dt;
  time_ += dt;
  check_fall(ev);
  return ev;
}

// One step on frictional ground: contacts from the feet's spheres against the ground plane, the
// step, then what the contacts applied; the swing foot loaded above touchdown_force after it
// has lifted is the impact, and the stance frame follows the stance foot (slip, rotation about
// the vertical) at every step.
StepEvents OdePlant::frictional_step(double dt, StepEvents& ev) {
  const RobotBodies before = bodies();
  make_foot_contacts(dt, nullptr);
  solve_step(dt);
  update_contacts(ev);
  resolve_coulomb(dt, before, ev);
  advance_push(dt);
  const Leg swing = other(frame_.stance);
  const FootContact& sw = feet_[swing == Leg::Right ? 0 : 1];
  // swing_max_height_: the highest the swing foot point has been in this step (check_fall).
  if (sw.contact && sw.normal_force() >= config_.touchdown_force && swing_max_height_ - config_.foot_radius > config_.lift_height) {
    const RobotBodies after = bodies();
    last_impact_.frame_minus = frame_;
    last_impact_.bodies_minus = before;
    last_impact_.minus = state_from_bodies(frame_, before);
    frame_ = frame_at_foot(model_, after, swing);
    impact_impulse_ = sw.force * dt;
    last_impact_.frame_plus = frame_;
    last_impact_.bodies_plus = after;
    last_impact_.plus = state_from_bodies(frame_, after);
    last_impact_.time = time_ + dt;
    ++step_index_;
    swing_max_height_ = clearance(foot_position(model_, after, other(frame_.stance)));
    ev.impact = true;
  } else {
    frame_ = frame_at_foot(model_, bodies(), frame_.stance);  // the frame follows the stance foot
  }
  pivot_force_ = feet_[frame_.stance == Leg::Right ? 0 : 1].force;
  torso_accel_ = (bodies()[kPhysTorso].v - before[kPhysTorso].v) / dt;
  time_ += dt;
  check_fall(ev);
  return ev;
}

// The feet's contact joints for one step of dt. bound == nullptr: ODE's friction pyramid with
// its rows indexed to the normal row (dContactApprox1). Otherwise the re-solve of
// resolve_coulomb: per foot, the first friction direction along `bound->dir`, its row bounded in
// force by bound->t1 [N], the second by bound->t2, the spin by bound->spin [N m].
void OdePlant::make_foot_contacts(double dt, const FrictionBound* bound) {
  Impl& m = *impl_;
  dJointGroupEmpty(m.contacts);
  const double kp = config_.contact_stiffness, kd = config_.contact_damping;
  const double spin = (2.0 / 3.0) * config_.patch_radius;  // torsional friction of a uniform disc, per mu F_n
  for (int leg = 0; leg < 2; ++leg) {
    m.touching[leg] = false;
    const std::optional<dContactGeom> g = m.ground->contact(m.foot[leg]);
    if (!g) continue;
    if (!bound) {
      m.mu[leg] = config_.terrain.friction_at(g->pos[0], g->pos[1], config_.friction_coefficient);
      m.normal[leg] = Eigen::Vector3d(g->normal[0], g->normal[1], g->normal[2]).normalized();
    }
    dContact c{};
    c.geom = *g;
    // Axis-dependent: mu and mu2 for the two tangents, rho and rho2 (rolling, none: the foot is a
    // point with a patch, not a ball) apart from rhoN (spinning, the patch's torsional friction).
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactRolling | dContactAxisDep;
    if (bound && !bound[leg].pyramid) {
      const FrictionBound& b = bound[leg];
      c.surface.mode |= dContactFDir1;
      c.fdir1[0] = b.dir.x(), c.fdir1[1] = b.dir.y(), c.fdir1[2] = b.dir.z();
      c.surface.mu = b.t1;
      c.surface.mu2 = b.t2;
      c.surface.rhoN = b.spin;
    } else {
      c.surface.mode |= dContactApprox1;
      c.surface.mu = c.surface.mu2 = m.mu[leg];
      c.surface.rhoN = m.mu[leg] * spin;
    }
    c.surface.rho = c.surface.rho2 = 0;
    c.surface.soft_erp = dt * kp / (dt * kp + kd);
    c.surface.soft_cfm = 1.0 / (dt * kp + kd);
    dJointID j = dJointCreateContact(m.world, m.contacts, &c);
    dJointAttach(j, m.body[leg == 0 ? kPhysRightTibia : kPhysLeftTibia], nullptr);
    m.foot_feedback[leg] = dJointFeedback{};
    dJointSetFeedback(j, &m.foot_feedback[leg]);
    m.touching[leg] = true;
  }
}

// The velocity of the tibia's material point where foot `leg`'s sphere touches ground of normal n
// (its lowest point): the slip, in the tangent plane, is what Coulomb friction opposes. The foot
// point at the sphere's centre also moves as the sphere rolls.
Eigen::Vector3d OdePlant::contact_point_velocity(const RobotBodies& b, int leg, const Eigen::Vector3d& n) const {
  const Eigen::Vector3d at = foot_position(model_, b, leg == 0 ? Leg::Right : Leg::Left) - config_.foot_radius * n;
  const BodyState& t = b[leg == 0 ? kPhysRightTibia : kPhysLeftTibia];
  return t.v + t.w.cross(at - t.p);
}

// ODE's LCP (dWorldStep) bounds a friction row indexed to its normal row by mu times the normal
// force known when the row enters the pivoting, not the final one. Where the normal force changes
// within the solve (a touchdown, the ticks after it) the result leaves the cone: measured
// |F_t|/F_n up to 1.37 at mu 0.7. Its pyramid also puts a sliding foot's friction on a corner
// (both tangents at mu F_n), not against the slip: measured 37 degrees off it, with |F_t|/F_n 0.63
// at mu 0.7, on a foot that then slid on at 2.4 m/s. Then the step is redone from the same state,
// each foot in one of three ways:
//   * sliding (its contact point faster than kSlideSpeed at the step's start): friction b against
//     that slip and nothing across it (Coulomb's law for a sliding contact);
//   * stopped within the step along that slip (the friction there below b): the pyramid again,
//     which can hold it in both directions;
//   * off the cone in the pyramid: b along the tangential force of the last solve, nothing across
//     it (the spin mu (2/3) patch_radius b / mu throughout).
// b is solved for b = mu F_n(b) by the secant method: until every foot sticks inside the cone, or
// slides with b within kCoulombTolerance / 2 of mu F_n (at most kCoulombPasses solves; a step still
// off it is counted in coulomb_unresolved_).
void OdePlant::resolve_coulomb(double dt, const RobotBodies& before, StepEvents& ev) {
  constexpr int kCoulombPasses = 8;
  constexpr double kSlideSpeed = 0.01;  // [m/s]: below it, the ground's compliance, not a slide
  const double* mu = impl_->mu;         // each foot's, where it touches
  const double spin = (2.0 / 3.0) * config_.patch_radius;
  auto tangential = [](const FootContact& f) { return f.tangential_force(); };
  auto normal = [](const FootContact& f) { return std::max(f.normal_force(), 0.0); };
  enum class Mode { Pyramid, AgainstSlip, AlongForce };
  Mode mode[2] = {Mode::Pyramid, Mode::Pyramid};
  Eigen::Vector3d slip[2];
  bool redo = false;
  for (int leg = 0; leg < 2; ++leg) {
    const FootContact& f = feet_[leg];
    if (!f.contact) continue;
    const Eigen::Vector3d& n = impl_->normal[leg];
    const Eigen::Vector3d v = contact_point_velocity(before, leg, n);
    slip[leg] = v - v.dot(n) * n;
    if (slip[leg].norm() > kSlideSpeed) {
      const Eigen::Vector3d t = f.force - f.normal_force() * n;
      const bool against = t.norm() > 0 && -t.dot(slip[leg]) >= t.norm() * slip[leg].norm() * (1 - kCoulombTolerance);
      const bool on_cone = std::abs(tangential(f) - mu[leg] * normal(f)) <= kCoulombTolerance * mu[leg] * normal(f);
      if (!against || !on_cone) mode[leg] = Mode::AgainstSlip, redo = true;
    } else if (tangential(f) > mu[leg] * normal(f) * (1 + kCoulombTolerance)) {
      mode[leg] = Mode::AlongForce, redo = true;
    }
  }
  if (!redo) return;
  ++coulomb_resolves_;
  FrictionBound bound[2];
  double b_prev[2] = {}, g_prev[2] = {};
  bool secant[2] = {false, false};
  for (int leg = 0; leg < 2; ++leg) bound[leg].t1 = mu[leg] * normal(feet_[leg]);
  for (int pass = 0; pass < kCoulombPasses; ++pass) {
    for (int leg = 0; leg < 2; ++leg) {
      const Eigen::Vector3d& f = feet_[leg].force;
      const Eigen::Vector3d& n = impl_->normal[leg];
      const Eigen::Vector3d t = f - f.dot(n) * n;                      // in the ground's tangent plane
      const Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n.x() * n;  // no tangential force yet: any tangent
      bound[leg].pyramid = mode[leg] == Mode::Pyramid;
      bound[leg].dir = mode[leg] == Mode::AgainstSlip ? slip[leg].normalized() : t.norm() > 1e-9 ? t.normalized() : x.normalized();
      bound[leg].t2 = 0;
      bound[leg].spin = spin * bound[leg].t1;
    }
    restore(before);
    make_foot_contacts(dt, bound);
    solve_step(dt);
    update_contacts(ev);
    bool settled = true;
    for (int leg = 0; leg < 2; ++leg) {
      const FootContact& f = feet_[leg];
      if (!f.contact) continue;
      const double b = bound[leg].t1, g = mu[leg] * normal(f) - b;
      if (mode[leg] == Mode::Pyramid) {  // stopped: it must stay inside the cone
        if (tangential(f) > mu[leg] * normal(f) * (1 + kCoulombTolerance)) mode[leg] = Mode::AlongForce, settled = false;
        continue;
      }
      const bool sliding = tangential(f) >= b * (1 - 1e-6) - 1e-9;
      if (mode[leg] == Mode::AgainstSlip && !sliding) {  // stopped along its slip within the step
        mode[leg] = Mode::Pyramid, settled = false;
        continue;
      }
      if (sliding ? std::abs(g) > 0.5 * kCoulombTolerance * b : tangential(f) > mu[leg] * normal(f) * (1 + kCoulombTolerance))
        settled = false;
      double next = mu[leg] * normal(f);  // the fixed point's step; the secant's once two slides are known
      if (sliding && secant[leg] && std::abs(g - g_prev[leg]) > 1e-12) next = b - g * (b - b_prev[leg]) / (g - g_prev[leg]);
      b_prev[leg] = b, g_prev[leg] = g, secant[leg] = sliding;
      bound[leg].t1 = std::max(next, 0.0);
    }
    if (settled) return;
  }
  ++coulomb_unresolved_;
}

void OdePlant::update_contacts(const StepEvents&) {
  Impl& m = *impl_;
  const RobotBodies b = bodies();
  for (int leg = 0; leg < 2; ++leg) {
    FootContact& f = feet_[leg];
    f.contact = m.touching[leg];
    f.normal = m.touching[leg] ? m.normal[leg] : Eigen::Vector3d::UnitZ();
    const Leg l = leg == 0 ? Leg::Right : Leg::Left;
    f.force = m.touching[leg] ? vec(m.foot_feedback[leg].f1) : Eigen::Vector3d::Zero();
    // The contact acts at the sphere's lowest point; t1 is about the tibia's COM. In contact the
    // velocity is that point's (the slip), else the foot point's.
    const Eigen::Vector3d at = foot_position(model_, b, l) - config_.foot_radius * f.normal;
    const BodyState& t = b[leg == 0 ? kPhysRightTibia : kPhysLeftTibia];
    f.velocity = m.touching[leg] ? contact_point_velocity(b, leg, f.normal) : foot_velocity(model_, b, l);
    f.yaw_moment = m.touching[leg] ? (vec(m.foot_feedback[leg].t1) - (at - t.p).cross(f.force)).z() : 0.0;
  }
}

void OdePlant::apply_torques() {
  Impl& m = *impl_;
  // Joint torques as equal and opposite body torques about the joint axes.
  const int femur[2] = {kPhysRightFemur, kPhysLeftFemur}, tibia[2] = {kPhysRightTibia, kPhysLeftTibia};
  const Eigen::Matrix3d Rt = rotation(m.body[kPhysTorso]);
  for (int leg = 0; leg < 2; ++leg) {
    const Eigen::Matrix3d Rf = rotation(m.body[femur[leg]]);
    const Eigen::Vector3d roll = applied_torque_(3 * leg + 0) * Rt.col(0);
    const Eigen::Vector3d pitch = applied_torque_(3 * leg + 1) * Rf.col(1);
    const Eigen::Vector3d knee = applied_torque_(3 * leg + 2) * Rf.col(1);
    add_torque(m.body[femur[leg]], roll + pitch - knee);
    add_torque(m.body[kPhysTorso], -(roll + pitch));
    add_torque(m.body[tibia[leg]], knee);
  }
  for (int l = 0; l < kNumLinks; ++l) {
    const Eigen::Vector3d f = push_force(l);
    if (f.squaredNorm() > 0) dBodyAddForce(m.body[l], f.x(), f.y(), f.z());
  }
}

void OdePlant::solve_step(double dt) {
  apply_torques();
  // ODE corrects joint drift with velocity ERP * error / dt; scale ERP with shorter steps so the
  // correction stays what a full step applies.
  const double nominal = config_.dt();
  if (dt < nominal) dWorldSetERP(impl_->world, config_.erp * dt / nominal);
  dWorldStep(impl_->world, dt);
  if (dt < nominal) dWorldSetERP(impl_->world, config_.erp);
}

void OdePlant::world_step(double dt) {
  solve_step(dt);
  pivot_force_ = vec(impl_->feedback.f1);
  if (impl_->pivot) {  // the pin's moment about the vertical through the foot point (t1 is about the tibia's COM)
    dBodyID tib = dJointGetBody(impl_->pivot, 0);
    const Eigen::Vector3d anchor = [&] {
      dVector3 a;
      dJointGetUniversalAnchor(impl_->pivot, a);
      return vec(a);
    }();
    pivot_yaw_moment_ = (vec(impl_->feedback.t1) - (anchor - vec(dBodyGetPosition(tib))).cross(pivot_force_)).z();
  }
  advance_push(dt);
}

void OdePlant::restore(const RobotBodies& b) {
  for (int l = 0; l < kNumLinks; ++l) {
    dBodyID body = impl_->body[l];
    dBodySetPosition(body, b[l].p.x(), b[l].p.y(), b[l].p.z());
    set_rotation(body, b[l].R);
    dBodySetLinearVel(body, b[l].v.x(), b[l].v.y(), b[l].v.z());
    dBodySetAngularVel(body, b[l].w.x(), b[l].w.y(), b[l].w.z());
  }
}

void OdePlant::do_impact(const RobotBodies& b, StepEvents& ev) {
  // The pivot moves to the swing foot; ODE resolves the inelastic impulse in one very short
  // step so gravity and torques contribute negligibly ([PA eq. 4] [PA eq. 5]).
  const Leg swing = other(frame_.stance);
  last_impact_.frame_minus = frame_;
  last_impact_.bodies_minus = b;
  last_impact_.minus = state_from_bodies(frame_, b);
  frame_ = frame_at_foot(model_, b, swing);
  attach_pivot(swing);
  // ERP off for this step: with h tiny, ERP * (accumulated joint drift) / h would inject
  // spurious velocities; the step must be the pure velocity-level (inelastic) constraint.
  const double h = config_.impact_substep_s;
  dWorldSetERP(impl_->world, 0);
  dWorldStep(impl_->world, h);
  dWorldSetERP(impl_->world, config_.erp);
  impact_impulse_ = vec(impl_->feedback.f1) * h;
  // The sample that ends at the impact reports the new stance foot loaded with the impulse over
  // the tick (what a 1 kHz load cell integrates at touchdown), not the old foot's last force: a
  // pulling or light old stance must not hide the touchdown from the estimator (contact_force_on).
  pivot_force_ = impact_impulse_ / config_.dt();
  time_ += h;
  last_impact_.frame_plus = frame_;
  last_impact_.bodies_plus = bodies();
  last_impact_.plus = state_from_bodies(frame_, last_impact_.bodies_plus);
  last_impact_.time = time_;
  ++step_index_;
  swing_max_height_ = clearance(foot_position(model_, last_impact_.bodies_plus, other(swing)));
  ev.impact = true;
}

}  // namespace pivot
