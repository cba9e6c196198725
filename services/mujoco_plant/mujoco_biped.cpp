#include "mujoco_biped.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

namespace pivot::mujoco {

namespace {

constexpr const char* kJoints[6] = {"right_hip_roll", "right_hip_pitch", "right_knee", "left_hip_roll", "left_hip_pitch", "left_knee"};
constexpr const char* kLinks[5] = {"torso", "right_femur", "right_tibia", "left_femur", "left_tibia"};
constexpr const char* kFeet[2] = {"right_foot", "left_foot"};

int id_of(const mjModel* m, mjtObj type, const char* name, const char* what) {
  const int id = mj_name2id(m, type, name);
  if (id < 0)
    throw std::runtime_error(std::string("the MJCF has no ") + what + " named '" + name + "' (docs/hardware.md, The MuJoCo plant)");
  return id;
}

struct V3 {
  double x, y, z;
};
V3 cross(const V3& a, const V3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

}  // namespace

MujocoBiped::MujocoBiped(const std::string& path) {
  char error[1000] = "";
  model_ = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!model_) throw std::runtime_error("cannot load the MJCF " + path + ": " + error);
  data_ = mj_makeData(model_);
  torso_ = id_of(model_, mjOBJ_BODY, "torso", "body");
  bool ground = false;
  for (int g = 0; g < model_->ngeom; ++g) ground |= is_ground(g);
  if (!ground) throw std::runtime_error("the MJCF has no geom named 'ground' or 'ground_...' (docs/hardware.md, The MuJoCo plant)");
  for (int l = 0; l < 5; ++l) links_[l] = id_of(model_, mjOBJ_BODY, kLinks[l], "body");
  for (int k = 0; k < 2; ++k) foot_geom_[k] = id_of(model_, mjOBJ_GEOM, kFeet[k], "geom");
  for (int j = 0; j < 6; ++j) {
    const int joint = id_of(model_, mjOBJ_JOINT, kJoints[j], "joint");
    if (model_->jnt_type[joint] != mjJNT_HINGE) throw std::runtime_error(std::string("joint '") + kJoints[j] + "' is not a hinge");
    qpos_[j] = model_->jnt_qposadr[joint];
    dof_[j] = model_->jnt_dofadr[joint];
    actuator_[j] = id_of(model_, mjOBJ_ACTUATOR, kJoints[j], "motor");
  }
  if (model_->body_jntnum[torso_] != 1 || model_->jnt_type[model_->body_jntadr[torso_]] != mjJNT_FREE)
    throw std::runtime_error("the torso must have one free joint");
  mj_forward(model_, data_);
  read_feet();
}

MujocoBiped::~MujocoBiped() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

bool MujocoBiped::reset(const std::string& name) {
  const int key = mj_name2id(model_, mjOBJ_KEY, name.c_str());
  if (key < 0) return false;
  mj_resetDataKeyframe(model_, data_, key);
  mj_forward(model_, data_);
  read_feet();
  return true;
}

void MujocoBiped::perturb_joint_velocities(unsigned seed, double fraction, int stance) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-fraction, fraction);
  const FootReading before = feet_[stance];  // its velocity: at the contact point when on the ground
  for (int j = 0; j < 6; ++j) data_->qvel[dof_[j]] *= 1.0 + u(rng);
  mj_forward(model_, data_);
  read_feet();
  // The free joint's linear velocity (world frame) moves every point alike: take the change of the
  // stance foot's velocity back out of it, so the foot stays as it was on the ground.
  const int base = model_->jnt_dofadr[model_->body_jntadr[torso_]];
  for (int a = 0; a < 3; ++a) data_->qvel[base + a] -= feet_[stance].velocity[a] - before.velocity[a];
  mj_forward(model_, data_);
  read_feet();
}

void MujocoBiped::set_push(int body, const double force[3]) {
  clear_push();
  if (body < 0 || body >= 5) return;
  for (int i = 0; i < 3; ++i) data_->xfrc_applied[6 * links_[body] + i] = force[i];
}

void MujocoBiped::clear_push() { std::memset(data_->xfrc_applied, 0, sizeof(mjtNum) * 6 * model_->nbody); }

bool MujocoBiped::step(const std::array<double, 6>& torque, double tick_s) {
  for (int j = 0; j < 6; ++j) data_->ctrl[actuator_[j]] = torque[j];
  const int unstable = data_->warning[mjWARN_BADQACC].number;
  const int n = std::max(1, static_cast<int>(std::lround(tick_s / model_->opt.timestep)));
  for (int i = 0; i < n; ++i) mj_step(model_, data_);
  mj_forward(model_, data_);  // positions, contacts and forces at the tick's end
  read_feet();
  return data_->warning[mjWARN_BADQACC].number == unstable;
}

bool MujocoBiped::is_ground(int geom) const {
  const char* name = mj_id2name(model_, mjOBJ_GEOM, geom);
  return name && (std::strcmp(name, "ground") == 0 || std::strncmp(name, "ground_", 7) == 0);
}

void MujocoBiped::read_feet() {
  for (int k = 0; k < 2; ++k) {
    FootReading& f = feet_[k];
    f = FootReading{};
    double deepest = 1e9;
    for (int i = 0; i < data_->ncon; ++i) {
      const mjContact& c = data_->contact[i];
      const bool is1 = c.geom1 == foot_geom_[k], is2 = c.geom2 == foot_geom_[k];
      if (!(is1 || is2) || !is_ground(is1 ? c.geom2 : c.geom1)) continue;
      mjtNum local[6];
      mj_contactForce(model_, data_, i, local);  // contact frame: normal, two tangents, torsion
      // The force on geom2 along the frame's axes (the rows of c.frame; the normal from geom1 to
      // geom2); the foot's is the opposite when it is geom1.
      const double sign = is2 ? 1.0 : -1.0;
      for (int a = 0; a < 3; ++a) f.force[a] += sign * (c.frame[a] * local[0] + c.frame[3 + a] * local[1] + c.frame[6 + a] * local[2]);
      if (c.dim >= 4) f.yaw_moment += sign * c.frame[2] * local[3];
      if (c.dist < deepest) {  // the normal from the ground to the foot
        deepest = c.dist;
        for (int a = 0; a < 3; ++a) f.normal[a] = sign * c.frame[a];
      }
    }
    f.contact = f.normal_force() > 0;
    mjtNum vel[6];
    mj_objectVelocity(model_, data_, mjOBJ_GEOM, foot_geom_[k], vel, 0);  // world: angular, linear
    for (int a = 0; a < 3; ++a) {
      f.velocity[a] = vel[3 + a];
      f.point[a] = data_->geom_xpos[3 * foot_geom_[k] + a];
    }
    // In contact, the velocity of the foot's own point at the contact (radius r along -normal from the
    // centre): v + w x (-r n). Its horizontal part is the slip; a foot rolling on the ground has none.
    if (f.contact) {
      mjtNum d[3], w_x_d[3];
      mju_scl3(d, f.normal, -model_->geom_size[3 * foot_geom_[k]]);
      mju_cross(w_x_d, vel, d);
      mju_addTo3(f.velocity, w_x_d);
    }
  }
}

std::array<double, 6> MujocoBiped::joint_velocity() const {
  std::array<double, 6> v{};
  for (int j = 0; j < 6; ++j) v[j] = data_->qvel[dof_[j]];
  return v;
}

double MujocoBiped::torso_height() const {
  // Above the ground beneath it: a ray down onto the ground's geoms (group 2, docs/hardware.md).
  const mjtNum* p = data_->xipos + 3 * torso_;
  const mjtNum from[3] = {p[0], p[1], p[2] + 10.0}, down[3] = {0, 0, -1};
  const mjtByte ground_group[mjNGROUP] = {0, 0, 1, 0, 0, 0};
  int geom = -1;
  const mjtNum d = mj_ray(model_, data_, from, down, ground_group, 1, -1, &geom);
  return d < 0 ? p[2] : p[2] - (from[2] - d);  // no ground beneath: the height above z = 0
}

void MujocoBiped::sense(pivot_msg_SensorState& s) const {
  for (int j = 0; j < 6; ++j) {
    s.joint_position[j] = data_->qpos[qpos_[j]];
    s.joint_velocity[j] = data_->qvel[dof_[j]];
    s.joint_torque[j] = data_->actuator_force[actuator_[j]];
  }
  const mjtNum* q = data_->xquat + 4 * torso_;
  s.imu_orientation = {q[0], q[1], q[2], q[3]};
  // The free joint's velocity: linear in the world, angular in the torso frame (the gyro).
  const int dof = model_->jnt_dofadr[model_->body_jntadr[torso_]];
  s.imu_angular_velocity = {data_->qvel[dof + 3], data_->qvel[dof + 4], data_->qvel[dof + 5]};
  // Specific force in the torso frame: R^T (a - g), a the torso COM's acceleration.
  const mjtNum* R = data_->ximat + 9 * torso_;  // row-major, body -> world
  const double f[3] = {data_->qacc[dof] - model_->opt.gravity[0], data_->qacc[dof + 1] - model_->opt.gravity[1],
                       data_->qacc[dof + 2] - model_->opt.gravity[2]};
  s.imu_linear_acceleration = {R[0] * f[0] + R[3] * f[1] + R[6] * f[2], R[1] * f[0] + R[4] * f[1] + R[7] * f[2],
                               R[2] * f[0] + R[5] * f[1] + R[8] * f[2]};
  for (int k = 0; k < 2; ++k) {
    s.foot_contact[k] = feet_[k].contact;
    s.foot_normal_force[k] = std::max(0.0, feet_[k].normal_force());
  }
}

void MujocoBiped::truth(pivot_msg_GroundTruth& g, int stance) const {
  for (int l = 0; l < 5; ++l) {
    const int b = links_[l];
    g.links[l].position = {data_->xipos[3 * b], data_->xipos[3 * b + 1], data_->xipos[3 * b + 2]};
    g.links[l].orientation = {data_->xquat[4 * b], data_->xquat[4 * b + 1], data_->xquat[4 * b + 2], data_->xquat[4 * b + 3]};
  }
  // The whole robot: COM, its velocity and the momentum about it (MuJoCo's subtree quantities).
  mjData* d = data_;
  mj_subtreeVel(model_, d);
  const mjtNum* c = d->subtree_com + 3 * torso_;
  const mjtNum* v = d->subtree_linvel + 3 * torso_;
  const mjtNum* h = d->subtree_angmom + 3 * torso_;
  const double mass = model_->body_subtreemass[torso_];
  g.com_position = {c[0], c[1], c[2]};
  g.com_velocity = {v[0], v[1], v[2]};
  // The pivot: the stance foot's contact point (its sphere's lowest point); the stance frame's
  // origin the foot point (the sphere's centre), its heading from its tibia's y
  // axis (x = y_tibia x z), mirrored in y for the left leg (docs/robot.md).
  const FootReading& f = feet_[stance];
  const double radius = model_->geom_size[3 * foot_geom_[stance]];
  const V3 p{f.point[0] - radius * f.normal[0], f.point[1] - radius * f.normal[1], f.point[2] - radius * f.normal[2]};
  g.pivot_position = {p.x, p.y, p.z};
  const mjtNum* Rt = d->ximat + 9 * links_[stance == 0 ? 2 : 4];
  const V3 x = cross({Rt[1], Rt[4], Rt[7]}, {0, 0, 1});
  const double heading = std::atan2(x.y, x.x), ch = std::cos(heading), sh = std::sin(heading);
  const double sigma = stance == 0 ? 1.0 : -1.0;
  g.stance_heading = heading;
  const auto to_stance = [&](const V3& w) -> pivot_msg_Vector3 { return {ch * w.x + sh * w.y, sigma * (-sh * w.x + ch * w.y), w.z}; };
  const V3 r{c[0] - f.point[0], c[1] - f.point[1], c[2] - f.point[2]};  // from the foot point, the model's pivot
  g.com_stance = to_stance(r);
  g.com_velocity_stance = to_stance({v[0], v[1], v[2]});
  // L about the pivot [PA eq. 1]: about the COM plus m r x v; a pseudovector, so the mirror's
  // determinant (sigma) multiplies it once more.
  const V3 rv = cross(r, {v[0], v[1], v[2]});
  const pivot_msg_Vector3 L = to_stance({h[0] + mass * rv.x, h[1] + mass * rv.y, h[2] + mass * rv.z});
  g.angular_momentum = {sigma * L.x, sigma * L.y, sigma * L.z};
  g.pivot_force = to_stance({f.force[0], f.force[1], f.force[2]});
  for (int k = 0; k < 2; ++k) {
    g.feet[k].contact = feet_[k].contact;
    g.feet[k].force = {feet_[k].force[0], feet_[k].force[1], feet_[k].force[2]};
    g.feet[k].velocity = {feet_[k].velocity[0], feet_[k].velocity[1], feet_[k].velocity[2]};
    g.feet[k].yaw_moment = feet_[k].yaw_moment;
    g.feet[k].normal = {feet_[k].normal[0], feet_[k].normal[1], feet_[k].normal[2]};
  }
}

}  // namespace pivot::mujoco
