// pivot_table: the tick table of a walk (recording.csv, the input of pivot plot) from its
// MCAP recording (pivot walk's recording.mcap: GroundTruth + GaitReference), computed by the
// same code as the live monitor (pivot/dds/tick_record.hpp).
//   pivot_table RECORDING.mcap OUT.csv [--last S]   (--last: only the last S simulated seconds)
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/cli/command_line.hpp"
#include "pivot/dds/tick_record.hpp"
#include "pivot/sim/run_statistics.hpp"
#include "pivot/tap/cdr_decode.hpp"
#include "pivot/tap/idl_text.hpp"
#include "pivot/tap/mcap.hpp"

using namespace pivot;
using tap::Value;

namespace {

constexpr std::size_t kReferenceLag = 200;  // ticks

struct Missing : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const Value& field(const Value& v, const char* name) {
  if (const auto* o = std::get_if<Value::Object>(&v.v))
    for (const auto& f : o->fields)
      if (f.first == name) return f.second;
  throw Missing(std::string("no field '") + name + "'");
}
double num(const Value& v) {
  if (const auto* d = std::get_if<double>(&v.v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v.v)) return static_cast<double>(*i);
  if (const auto* u = std::get_if<std::uint64_t>(&v.v)) return static_cast<double>(*u);
  if (const auto* b = std::get_if<bool>(&v.v)) return *b;
  throw Missing("not a number");
}
std::uint64_t u64(const Value& v) {
  if (const auto* u = std::get_if<std::uint64_t>(&v.v)) return *u;
  if (const auto* i = std::get_if<std::int64_t>(&v.v)) return static_cast<std::uint64_t>(*i);
  throw Missing("not an integer");
}
template <std::size_t N>
void array(const Value& v, double (&out)[N]) {
  const auto* l = std::get_if<Value::List>(&v.v);
  if (!l || l->items.size() != N) throw Missing("array of the wrong size");
  for (std::size_t i = 0; i < N; ++i) out[i] = num(l->items[i]);
}
pivot_msg_Vector3 vec3(const Value& v) { return {num(field(v, "x")), num(field(v, "y")), num(field(v, "z"))}; }
pivot_msg_Leg leg(const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v.v)) return *s == "LEG_LEFT" ? pivot_msg_LEG_LEFT : pivot_msg_LEG_RIGHT;
  return num(v) == 1 ? pivot_msg_LEG_LEFT : pivot_msg_LEG_RIGHT;
}

pivot_msg_GroundTruth ground_truth(const Value& v) {
  pivot_msg_GroundTruth g{};
  g.seq = u64(field(v, "seq"));
  g.sim_time = num(field(v, "sim_time"));
  g.stance = leg(field(v, "stance"));
  g.step_index = static_cast<std::uint32_t>(u64(field(v, "step_index")));
  array(field(v, "q"), g.q);
  array(field(v, "qd"), g.qd);
  g.pivot_position = vec3(field(v, "pivot_position"));
  g.stance_heading = num(field(v, "stance_heading"));
  g.com_stance = vec3(field(v, "com_stance"));
  g.com_velocity_stance = vec3(field(v, "com_velocity_stance"));
  g.angular_momentum = vec3(field(v, "angular_momentum"));
  g.pivot_force = vec3(field(v, "pivot_force"));
  array(field(v, "applied_torque"), g.applied_torque);
  return g;
}

pivot_msg_GaitReference gait_reference(const Value& v) {
  pivot_msg_GaitReference r{};
  r.sensor_seq = u64(field(v, "sensor_seq"));
  r.time_to_impact = num(field(v, "time_to_impact"));
  r.xL_minus = num(field(v, "xL_minus"));
  r.yL_minus = num(field(v, "yL_minus"));
  r.yc_star = num(field(v, "yc_star"));
  r.zc_dot_target = num(field(v, "zc_dot_target"));
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("The tick table of a walk (recording.csv's columns) from its MCAP recording: pivot plot's input.", "pivot_table");
  std::string recording, table;
  double last = 0;
  app.add_option("recording", recording, "the walk's MCAP recording")->required();
  app.add_option("table", table, "the CSV to write")->required();
  app.add_option("--last", last, "only the ticks of the last S seconds (0: all)")->check(cli::NonNegative);
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  try {
    const BipedModel model(load_robot_parameters(resolve_config("robot.yaml")));
    std::map<std::uint16_t, tap::mcap::Schema> schemas;
    std::map<std::uint16_t, std::pair<std::string, tap::TypePtr>> channels;  // id -> topic, type
    std::map<std::uint64_t, pivot_msg_GaitReference> refs;
    std::deque<TickRecord> window;  // --last: the ticks of the last S seconds
    std::ofstream out(table);
    if (!out) throw std::runtime_error("cannot write " + table);
    write_recording_header(out);
    long rows = 0, bad = 0;
    std::deque<pivot_msg_GroundTruth> pending;
    auto emit = [&] {
      const pivot_msg_GroundTruth& g = pending.front();
      const auto ref = refs.find(g.seq);
      const TickRecord r = dds::tick_record(g, ref != refs.end() ? &ref->second : nullptr, model);
      pending.pop_front();
      if (last > 0) {
        window.push_back(r);
        while (!window.empty() && window.front().t < r.t - last) window.pop_front();
      } else {
        write_recording_row(out, r);
        ++rows;
      }
    };
    tap::mcap::Handlers h;
    h.schema = [&](const tap::mcap::Schema& s) { schemas[s.id] = s; };
    h.channel = [&](const tap::mcap::Channel& c) {
      if (c.topic != "GroundTruth" && c.topic != "GaitReference") return;
      const auto& s = schemas.at(c.schema_id);
      channels[c.id] = {c.topic, tap::parse_idl(s.data, s.name)};
    };
    h.message = [&](const tap::mcap::Message& m) {
      const auto it = channels.find(m.channel_id);
      if (it == channels.end()) return;
      try {
        const Value v = tap::decode_sample(m.data, *it->second.second);
        if (it->second.first == "GaitReference") {
          const pivot_msg_GaitReference r = gait_reference(v);
          refs[r.sensor_seq] = r;
          while (refs.size() > 512) refs.erase(refs.begin());
          return;
        }
        const pivot_msg_GroundTruth g = ground_truth(v);
        if (!dds::finite_truth(g)) {
          ++bad;
          return;
        }
        // The GaitReference of a sample is computed after it and so recorded later: a tick
        // waits for kReferenceLag newer ticks before it is paired and written.
        pending.push_back(g);
        while (pending.size() > kReferenceLag) emit();
      } catch (const tap::CdrError&) {
        ++bad;
      } catch (const Missing&) {
        ++bad;
      }
    };
    const tap::mcap::ReadReport rep = tap::mcap::read_stream(recording, h);
    while (!pending.empty()) emit();
    for (const TickRecord& r : window) {
      write_recording_row(out, r);
      ++rows;
    }
    if (channels.empty()) throw std::runtime_error(recording + " has no GroundTruth channel");
    std::fprintf(stderr, "pivot_table: %ld ticks from %s%s%s\n", rows, recording.c_str(),
                 rep.footer ? "" : " (cut short: complete chunks only)",
                 bad ? (", " + std::to_string(bad) + " samples left out (undecodable or non-finite)").c_str() : "");
    return rows > 0 ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pivot_table: %s\n", e.what());
    return 3;
  }
}
