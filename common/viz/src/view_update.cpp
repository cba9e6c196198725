#include "pivot/viz/view_update.hpp"

#include <nlohmann/json.hpp>

namespace pivot::viz {

using nlohmann::json;

const char* const kViewSchemaName = "pivot.View";

namespace {
double finite(double v) { return std::isfinite(v) ? v : 0.0; }
}  // namespace

std::string view_json(const GroundTruthSample& g, double total_mass, double torque_limit,
                      const std::map<std::string, ServiceView>& services) {
  json torque = json::array();
  json joints = json::array();  // the torque's order: the physical joints (pivot/model/joint_map.hpp)
  for (int i = 0; i < g.applied_torque.size(); ++i) {
    torque.push_back(finite(g.applied_torque(i)));
    joints.push_back(physical_joint_name(i));
  }
  json svc = json::array();
  for (const auto& [name, s] : services)
    svc.push_back({{"name", name},
                   {"state", s.state},
                   {"loop_rate_hz", finite(s.loop_rate_hz)},
                   {"rejected", s.rejected},
                   {"inputs_lost", s.inputs_lost},
                   {"fallbacks", s.fallbacks},
                   {"source_switches", s.source_switches},
                   {"last_error", s.last_error},
                   {"age_s", finite(s.age_s)},
                   {"pid", s.pid},
                   {"uptime_s", finite(s.uptime_s)},
                   {"restarts", s.restarts},
                   {"helper_restarts", s.helper_restarts},
                   {"since_restart_s", finite(s.since_restart_s)}});
  return json{
      {"seq", g.seq},
      {"stamp_ns", g.stamp_ns},
      {"sim_time", finite(g.sim_time)},
      {"step", g.step_index},
      {"stance", leg_name(g.stance)},
      {"speed", finite(g.com_velocity.x())},
      {"com_height", finite(g.com.z())},
      {"com", {finite(g.com.x()), finite(g.com.y()), finite(g.com.z())}},  // world: its ground projection is drawn
      {"stance_foot", {finite(g.frame.origin.x()), finite(g.frame.origin.y()), finite(g.frame.origin.z())}},  // world: the footprints
      {"x_c", finite(g.com_stance.x())},
      {"y_c", finite(g.com_stance.y())},
      {"Lx_per_m", finite(g.angular_momentum.x() / total_mass)},
      {"Ly_per_m", finite(g.angular_momentum.y() / total_mass)},
      {"torque", torque},
      {"torque_joints", joints},
      {"torque_limit", torque_limit},
      {"fallen", g.fallen},
      {"fall_reason", g.fall_reason},
      {"late_command_ticks", g.late_command_ticks},
      {"command_source", g.command_source},
      {"source_switches", g.source_switches},
      {"damping_ticks", g.damping_ticks},
      {"estopped", g.estopped},
      {"services", svc}}
      .dump();
}

const std::string& view_json_schema() {
  static const std::string s = json{{"title", "pivot.View"},
                                    {"type", "object"},
                                    {"properties",
                                     {{"seq", {{"type", "integer"}}},
                                      {"stamp_ns", {{"type", "integer"}}},
                                      {"sim_time", {{"type", "number"}}},
                                      {"step", {{"type", "integer"}}},
                                      {"stance", {{"type", "string"}}},
                                      {"speed", {{"type", "number"}}},
                                      {"com_height", {{"type", "number"}}},
                                      {"com", {{"type", "array"}, {"items", {{"type", "number"}}}}},
                                      {"stance_foot", {{"type", "array"}, {"items", {{"type", "number"}}}}},
                                      {"x_c", {{"type", "number"}}},
                                      {"y_c", {{"type", "number"}}},
                                      {"Lx_per_m", {{"type", "number"}}},
                                      {"Ly_per_m", {{"type", "number"}}},
                                      {"torque", {{"type", "array"}, {"items", {{"type", "number"}}}}},
                                      {"torque_joints", {{"type", "array"}, {"items", {{"type", "string"}}}}},
                                      {"torque_limit", {{"type", "number"}}},
                                      {"fallen", {{"type", "boolean"}}},
                                      {"fall_reason", {{"type", "string"}}},
                                      {"late_command_ticks", {{"type", "integer"}}},
                                      {"command_source", {{"type", "string"}}},
                                      {"source_switches", {{"type", "integer"}}},
                                      {"damping_ticks", {{"type", "integer"}}},
                                      {"estopped", {{"type", "boolean"}}},
                                      {"services", {{"type", "array"}, {"items", {{"type", "object"}}}}}}}}
                                   .dump();
  return s;
}

}  // namespace pivot::viz
