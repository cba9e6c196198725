// pivot_mjcf: the MuJoCo model (MJCF) of the five-link biped, generated from robot.yaml, the
// physics section of plant.yaml and the named initial states (initial_states.yaml). It is the
// only input of services/mujoco_plant besides the IDL, so the names below are a contract
// (docs/hardware.md, "The MuJoCo plant"):
//   body "torso" (frame at its COM, free joint "root"); hinge joints and motors named
//   right_hip_roll, right_hip_pitch, right_knee, left_hip_roll, left_hip_pitch, left_knee in the
//   SensorState order (hip: femur = torso Rx(roll) Ry(pitch); knee: tibia = femur Ry(knee));
//   foot spheres "right_foot", "left_foot" (centred on the point foot); the ground: geoms named
//   "ground" (the plane, or the terrain's height field) and "ground_patch_N" (terrain.yaml's
//   friction patches, boxes 1 mm proud of the ground), all in geom group 2;
//   one keyframe per initial state, by its name (SimControl SIM_RESET), the state placed with
//   its stance foot sphere resting on the ground.
// Contact: Coulomb friction mu and the torsional friction of a uniform disc of patch_radius,
// mu (2/3) patch_radius, as the ODE plant's frictional contact (docs/robot.md).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "pivot/cli/command_line.hpp"
#include "pivot/config/yaml_reader.hpp"
#include "pivot/initial_state/initial_states_config.hpp"
#include "pivot/log.hpp"
#include "pivot/model/joint_map.hpp"
#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/plant/plant_config_loader.hpp"

using namespace pivot;

namespace {

constexpr double kTimestep = 0.0005;            // [s]: two MuJoCo steps per 1 kHz tick
constexpr double kContactTimeConstant = 0.004;  // solref: >= 2 timesteps; stiff ground, critically damped

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(10);
  s << v.x() << " " << v.y() << " " << v.z();
  return s.str();
}

std::string inertial(const LinkInertia& li, double com_z) {
  std::ostringstream s;
  s.precision(10);
  s << "<inertial pos=\"0 0 " << com_z << "\" mass=\"" << li.mass << "\" diaginertia=\"" << li.inertia(0, 0) << " " << li.inertia(1, 1)
    << " " << li.inertia(2, 2) << "\"/>";
  return s.str();
}

// qpos and qvel of a keyframe: the free joint (torso COM in the world, its orientation; its
// linear velocity in the world, its angular velocity in the torso frame), then the six joints.
std::string keyframe(const BipedModel& model, const InitialState& s, double foot_radius) {
  StanceFrame frame;
  frame.stance = s.stance;
  frame.origin = Eigen::Vector3d(0, 0, foot_radius);
  const RobotBodies b = bodies_from_state(model, frame, s.state.q, s.state.qd);
  const JointReadings j = joint_readings(b);
  const BodyState& t = b[kPhysTorso];
  const Eigen::Quaterniond quat(t.R);
  const Eigen::Vector3d w_local = t.R.transpose() * t.w;
  std::ostringstream o;
  o.precision(12);
  o << "    <key name=\"" << s.name << "\" qpos=\"" << vec(t.p) << " " << quat.w() << " " << quat.x() << " " << quat.y() << " " << quat.z();
  for (int i = 0; i < kNumActuated; ++i) o << " " << j.position(i);
  o << "\" qvel=\"" << vec(t.v) << " " << vec(w_local);
  for (int i = 0; i < kNumActuated; ++i) o << " " << j.velocity(i);
  o << "\"/>\n";
  return o.str();
}

// The friction vector of a ground geom: Coulomb mu, the patch's torsional mu (2/3) patch_radius, no rolling.
std::string friction(double mu, const PlantConfig& physics) {
  std::ostringstream s;
  s.precision(10);
  s << mu << " " << mu * (2.0 / 3.0) * physics.patch_radius << " 0";
  return s.str();
}

// The ground's geoms (and, for a height field, its asset): priority 1, so a contact takes the
// ground's friction, not the larger of the ground's and the foot's.
struct Ground {
  std::string asset, geoms;
};

constexpr double kPatchProud = 0.001;        // a friction patch's top above the ground [m]
constexpr double kHeightFieldRest = 0.0005;  // the stance foot's start into a height field [m]

// `hfield_file`: where the height field's samples go (MuJoCo's binary format: int32 rows, int32
// columns, float32 rows x columns, row 0 at the lowest y; MuJoCo scales them to [0, 1] of the
// geom's elevation), named in the MJCF relative to it.
Ground ground(const PlantConfig& physics, const std::string& hfield_file) {
  const Terrain& t = physics.terrain;
  const std::string common =
      "contype=\"1\" conaffinity=\"1\" condim=\"4\" priority=\"1\" group=\"2\" solref=\"" + std::to_string(kContactTimeConstant) + " 1\"";
  Ground g;
  std::ostringstream o;
  o.precision(10);
  if (t.flat()) {
    o << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" " << common << " friction=\""
      << friction(physics.friction_coefficient, physics) << "\"/>\n";
  } else {
    if (hfield_file.empty()) throw std::runtime_error("a terrain with height features needs -o FILE (its height field goes beside it)");
    const HeightGrid h = sample_heights(t);
    const auto [lo, hi] = std::minmax_element(h.z.begin(), h.z.end());
    const double base = *lo, rise = std::max(*hi - *lo, 1e-6);
    std::ofstream f(hfield_file, std::ios::binary);
    const std::int32_t rows = h.ny, cols = h.nx;
    f.write(reinterpret_cast<const char*>(&rows), sizeof rows);
    f.write(reinterpret_cast<const char*>(&cols), sizeof cols);
    for (double z : h.z) {
      const float v = static_cast<float>(z - base);
      f.write(reinterpret_cast<const char*>(&v), sizeof v);
    }
    if (!f) throw std::runtime_error("cannot write " + hfield_file);
    const double half_x = 0.5 * (h.nx - 1) * h.dx, half_y = 0.5 * (h.ny - 1) * h.dx;
    std::ostringstream a;
    a.precision(10);
    a << "    <hfield name=\"terrain\" file=\"" << std::filesystem::path(hfield_file).filename().string() << "\" size=\"" << half_x << " "
      << half_y << " " << rise << " 0.5\"/>\n";
    g.asset = a.str();
    o << "    <geom name=\"ground\" type=\"hfield\" hfield=\"terrain\" pos=\"" << h.x0 + half_x << " " << h.y0 + half_y << " " << base
      << "\" " << common << " friction=\"" << friction(physics.friction_coefficient, physics) << "\"/>\n";
  }
  // Friction patches: boxes on ground that is level under them (a patch on a slope or rough
  // ground has no box shape; refused).
  for (std::size_t k = 0; k < t.friction.size(); ++k) {
    const FrictionPatch& p = t.friction[k];
    const double x0 = std::max(p.from_x, t.x_min), x1 = std::min(p.to_x, t.x_max);
    const double y0 = std::max(p.y_min, t.y_min), y1 = std::min(p.y_max, t.y_max);
    if (!(x1 > x0 && y1 > y0)) continue;
    double zmin = 1e9, zmax = -1e9;
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const double z = t.height(x0 + (x1 - x0) * i / 40.0, y0 + (y1 - y0) * j / 40.0);
        zmin = std::min(zmin, z);
        zmax = std::max(zmax, z);
      }
    if (zmax - zmin > 1e-4)
      throw std::runtime_error("friction patch " + std::to_string(k) +
                               " lies on ground that is not level; the MJCF has boxes only for level patches");
    o << "    <geom name=\"ground_patch_" << k << "\" type=\"box\" pos=\"" << 0.5 * (x0 + x1) << " " << 0.5 * (y0 + y1) << " "
      << zmax + kPatchProud - 0.05 << "\" size=\"" << 0.5 * (x1 - x0) << " " << 0.5 * (y1 - y0) << " 0.05\" " << common << " friction=\""
      << friction(p.mu, physics) << "\" rgba=\"0.55 0.7 0.9 1\"/>\n";
  }
  g.geoms = o.str();
  return g;
}

std::string mjcf(const RobotParameters& p, const PlantConfig& physics, const InitialStates& states, const BipedModel& model,
                 const std::string& hfield_file) {
  std::ostringstream o;
  o.precision(10);
  const double torsional = physics.friction_coefficient * (2.0 / 3.0) * physics.patch_radius;
  const Ground g = ground(physics, hfield_file);
  o << "<!-- Generated by `deploy/pivot mjcf` from robot.yaml, plant.yaml (physics) and initial_states.yaml; do not edit.\n"
       "     The names are services/mujoco_plant's contract (docs/hardware.md). -->\n"
       "<mujoco model=\"pivot_biped\">\n"
       "  <compiler angle=\"radian\" autolimits=\"true\"/>\n"
    << "  <option timestep=\"" << kTimestep << "\" gravity=\"0 0 " << -p.gravity << "\" integrator=\"Euler\" cone=\"elliptic\"/>\n"
    << "  <default>\n"
       "    <geom contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n"
       "    <joint damping=\"0\" armature=\"0\" limited=\"false\"/>\n"
    << "    <motor ctrllimited=\"true\" ctrlrange=\"" << -p.torque_limit << " " << p.torque_limit << "\"/>\n"
    << "  </default>\n";
  if (!g.asset.empty()) o << "  <asset>\n" << g.asset << "  </asset>\n";
  o << "  <worldbody>\n" << g.geoms;
  const Eigen::Vector3d box = p.torso_box;
  o << "    <body name=\"torso\">\n"
       "      <freejoint name=\"root\"/>\n"
    << "      " << inertial(p.torso(), 0) << "\n"
    << "      <geom type=\"box\" size=\"" << vec(box / 2) << "\" rgba=\"0.6 0.6 0.65 1\"/>\n";
  for (const char* side : {"right", "left"}) {
    const double y = std::string(side) == "right" ? -p.hip_half_width : p.hip_half_width;
    const char* rgba = std::string(side) == "right" ? "0.85 0.33 0.1 1" : "0 0.45 0.74 1";
    o << "      <body name=\"" << side << "_femur\" pos=\"0 " << y << " " << -p.torso_com_height << "\">\n"
      << "        <joint name=\"" << side << "_hip_roll\" type=\"hinge\" axis=\"1 0 0\"/>\n"
      << "        <joint name=\"" << side << "_hip_pitch\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "        " << inertial(p.femur(), -p.femur_com) << "\n"
      << "        <geom type=\"cylinder\" fromto=\"0 0 0 0 0 " << -p.femur_length << "\" size=\"" << p.femur_radius << "\" rgba=\"" << rgba
      << "\"/>\n"
      << "        <body name=\"" << side << "_tibia\" pos=\"0 0 " << -p.femur_length << "\">\n"
      << "          <joint name=\"" << side << "_knee\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "          " << inertial(p.tibia(), -p.tibia_com) << "\n"
      << "          <geom type=\"cylinder\" fromto=\"0 0 0 0 0 " << -p.tibia_length << "\" size=\"" << p.tibia_radius << "\" rgba=\""
      << rgba << "\"/>\n"
      << "          <geom name=\"" << side << "_foot\" type=\"sphere\" pos=\"0 0 " << -p.tibia_length << "\" size=\"" << physics.foot_radius
      << "\" mass=\"0\" contype=\"1\" conaffinity=\"0\" condim=\"4\" friction=\"" << physics.friction_coefficient << " " << torsional
      << " 0\" solref=\"" << kContactTimeConstant << " 1\" group=\"0\" rgba=\"" << rgba << "\"/>\n"
      << "        </body>\n"
      << "      </body>\n";
  }
  o << "    </body>\n"
       "  </worldbody>\n"
       "  <actuator>\n";
  for (const char* side : {"right", "left"})
    for (const char* j : {"hip_roll", "hip_pitch", "knee"})
      o << "    <motor name=\"" << side << "_" << j << "\" joint=\"" << side << "_" << j << "\" gear=\"1\"/>\n";
  o << "  </actuator>\n"
       "  <keyframe>\n";
  // The walk starts at the origin, on the ground there. A height field's surface is MuJoCo's float32
  // samples, and its collider reports no contact for a foot resting exactly on it (the plane's does):
  // the stance foot starts kHeightFieldRest into it, so the first sample reports it on the ground.
  const double rest = physics.terrain.flat() ? 0.0 : kHeightFieldRest;
  for (const auto& [name, s] : states) o << keyframe(model, s, physics.foot_radius + physics.terrain.height(0, 0) - rest);
  o << "  </keyframe>\n"
       "</mujoco>\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "The MuJoCo model of the biped (services/mujoco_plant's input), from robot.yaml, plant.yaml's physics section "
      "and initial_states.yaml (one keyframe per state).",
      "pivot_mjcf");
  std::string out = "-", robot = "robot.yaml", plant = "plant.yaml", initial = "initial_states.yaml", terrain;
  app.add_option("-o,--out", out, "output file (-: stdout)")->capture_default_str();
  app.add_option("--robot", robot, "robot file (deploy/config)")->capture_default_str();
  app.add_option("--plant", plant, "plant file (deploy/config): its physics section")->capture_default_str();
  app.add_option("--initial-states", initial, "initial states file (deploy/config)")->capture_default_str();
  app.add_option("--terrain", terrain,
                 "the ground: a terrain file (deploy/config/terrain/*.yaml) over plant.yaml's; with height features, its height "
                 "field is written beside the output, as OUT's name with .hfield.bin");
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  try {
    const RobotParameters p = load_robot_parameters(resolve_config(robot));
    const YamlReader plant_yaml = YamlReader::from_file(resolve_config(plant));
    PlantConfig physics;
    if (plant_yaml.has("physics")) physics = load_plant_config(plant_yaml.child("physics"));
    physics.contact = ContactModel::Frictional;  // the MuJoCo plant's feet are always frictional
    const std::string terrain_file = terrain.empty() ? plant_terrain_path(plant_yaml, resolve_config(plant)) : resolve_config(terrain);
    if (!terrain_file.empty()) set_terrain_file(physics, terrain_file);
    const BipedModel model(p);
    const InitialStates states = load_initial_states(resolve_config(initial), model);
    const std::string hfield = out == "-" ? "" : std::filesystem::path(out).replace_extension(".hfield.bin").string();
    const std::string text = mjcf(p, physics, states, model, hfield);
    if (out == "-") {
      std::cout << text;
    } else {
      std::ofstream f(out);
      if (!(f << text)) throw std::runtime_error("cannot write " + out);
      std::fprintf(stderr, "wrote %s (%zu keyframes)\n", out.c_str(), states.size());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pivot_mjcf: %s\n", e.what());
    return 1;
  }
  return 0;
}
