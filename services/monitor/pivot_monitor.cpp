// pivot_monitor: watches a running stack over DDS (GroundTruth, GaitReference, MpcDiagnostics,
// SensorState/JointCommand for latency, ServiceStatus), prints one line per step and writes the
// run folder: summary.json, steps.csv (and with --csv the tick table recording.csv).
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "GaitReference.h"
#include "GroundTruth.h"
#include "JointCommand.h"
#include "MpcDiagnostics.h"
#include "SensorState.h"
#include "ServiceStatus.h"
#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/tick_record.hpp"
#include "pivot/log.hpp"
#include "pivot/sim/run_statistics.hpp"

using namespace pivot;
using Clock = std::chrono::steady_clock;

namespace {
// Restarts counted by the supervisor (pivot up writes them to $PIVOT_SUPERVISOR_STATUS).
std::string supervisor_restarts() {
  const char* path = std::getenv("PIVOT_SUPERVISOR_STATUS");
  if (!path) return "null";
  std::ifstream f(path);
  std::string key, value;
  while (f >> key >> value)
    if (key == "restarts") return value;
  return "null";
}
}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "monitor";
  std::string out = "run/walk";
  double seconds = 30, timeout = 60;
  bool csv = false;
  int domain = dds::domain_from_env(0);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--seconds" && i + 1 < argc) seconds = std::stod(argv[++i]);
    else if (a == "--timeout" && i + 1 < argc) timeout = std::stod(argv[++i]);
    else if (a == "--domain" && i + 1 < argc) domain = std::stoi(argv[++i]);
    else if (a == "--csv") csv = true;
    else { std::cerr << "usage: pivot_monitor [--out DIR] [--seconds S] [--timeout S] [--domain N] [--csv]\n"; return 2; }
  }
  dds::install_stop_handlers();
  try {
    const BipedModel model(load_robot_parameters(resolve_config("robot.yaml")));
    const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
    dds::Participant p(domain);
    dds::Topic t_truth(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
    dds::Topic t_ref(p, &pivot_msg_GaitReference_desc, "GaitReference", dds::qos::stream());
    dds::Topic t_diag(p, &pivot_msg_MpcDiagnostics_desc, "MpcDiagnostics", dds::qos::stream());
    dds::Topic t_sensor(p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
    dds::Topic t_cmd(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
    dds::Topic t_status(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status());
    dds::Reader<pivot_msg_GroundTruth> truth(p, t_truth, dds::qos::stream_history(4096));
    dds::Reader<pivot_msg_GaitReference> refs(p, t_ref, dds::qos::stream_history(4096));
    dds::Reader<pivot_msg_MpcDiagnostics> diags(p, t_diag, dds::qos::stream_history(4096));
    dds::Reader<pivot_msg_SensorState> sensors(p, t_sensor, dds::qos::stream_history(4096));
    dds::Reader<pivot_msg_JointCommand> cmds(p, t_cmd, dds::qos::command_stream_reader(4096));
    dds::Reader<pivot_msg_ServiceStatus> status(p, t_status, dds::qos::status());
    dds::WaitSet ws(p);
    ws.attach(truth);
    ws.attach(sensors);
    ws.attach(cmds);
    std::filesystem::create_directories(out);
    // The tick table only if asked for: pivot walk records every topic in recording.mcap, and
    // pivot plot derives the table from it (pivot_table). A 40-minute walk wrote 1.5 GB of CSV.
    std::unique_ptr<std::ofstream> rec;
    if (csv) {
      rec = std::make_unique<std::ofstream>(std::filesystem::path(out) / "recording.csv");
      write_recording_header(*rec);
    }
    RunStatistics stats(cc.gait, 0.7);
    std::map<std::uint64_t, pivot_msg_GaitReference> ref_by_seq;
    std::map<std::uint64_t, Clock::time_point> sensor_seen;
    // Constant memory for a run of any length: histogram percentiles (1 % resolution).
    StreamingQuantiles latency(0.1, 1e8), step_latency(0.1, 1e8), step_qp(1e-4, 1e4);
    std::uint64_t rejected = 0;
    auto reject = [&](const char* what, std::uint64_t seq) {
      if (rejected++ < 10 || rejected % 1000 == 0)
        log::warn(what, " ", seq, " has non-finite values: left out (", rejected, " so far)");
    };
    std::uint64_t commands = 0, deadline_misses = 0;
    RunOutcome outcome;
    unsigned step = 0;
    bool started = false;
    Clock::time_point first_command{}, last_command{};
    const auto t0 = Clock::now();
    std::printf("pivot walk: %5s %8s %9s %8s %8s %8s %9s %10s\n", "step", "t [s]", "speed m/s", "x_c+[m]", "L_y/m", "max|u|",
                "QP ms p50", "DDS us p50");
    while (!dds::stop_requested() && outcome.sim_seconds < seconds && !outcome.fallen) {
      if (Clock::now() - t0 > std::chrono::duration<double>(timeout) && !started) {
        log::error("no GroundTruth after ", timeout, " s: is the stack up (pivot up) on domain ", domain, "?");
        return 1;
      }
      ws.wait(std::chrono::milliseconds(50));
      while (auto s = sensors.take()) sensor_seen[s->seq] = Clock::now();
      while (auto c = cmds.take()) {
        const auto now = Clock::now();
        if (!commands++) first_command = now;
        last_command = now;
        const auto it = sensor_seen.find(c->sensor_seq);
        if (it != sensor_seen.end()) {  // the first answer (a hot standby answers too)
          const double us = std::chrono::duration<double, std::micro>(now - it->second).count();
          latency.add(us);
          step_latency.add(us);
          sensor_seen.erase(it);
        }
      }
      while (sensor_seen.size() > 5000) sensor_seen.erase(sensor_seen.begin());
      while (auto r = refs.take()) {
        if (!std::isfinite(r->time_to_impact) || !std::isfinite(r->xL_minus) || !std::isfinite(r->yL_minus) ||
            !std::isfinite(r->yc_star) || !std::isfinite(r->zc_dot_target)) {
          reject("GaitReference", r->sensor_seq);
          continue;
        }
        ref_by_seq[r->sensor_seq] = *r;
      }
      while (auto d = diags.take()) {
        if (!std::isfinite(d->solve_time_us) || d->solve_time_us < 0 || !std::isfinite(d->slack)) {
          reject("MpcDiagnostics", d->sensor_seq);
          continue;
        }
        step_qp.add(d->solve_time_us * 1e-3);
        stats.add_qp_solve(d->solve_time_us, static_cast<MpcStatus>(static_cast<int>(d->status)), d->slack);
      }
      while (auto st = status.take())
        if (std::string(st->name) == "plant") deadline_misses = st->deadline_misses;
      while (auto g = truth.take()) {
        if (!dds::finite_truth(*g)) {
          reject("GroundTruth", g->seq);
          continue;
        }
        started = true;
        const auto ref = ref_by_seq.find(g->seq);
        const TickRecord r = dds::tick_record(*g, ref != ref_by_seq.end() ? &ref->second : nullptr, model);
        while (!ref_by_seq.empty() && ref_by_seq.begin()->first + 100 < g->seq) ref_by_seq.erase(ref_by_seq.begin());
        stats.add_tick(r);
        if (rec) write_recording_row(*rec, r);
        outcome = {g->step_index, g->sim_time, static_cast<bool>(g->fallen), g->fall_reason, g->clamped_commands};
        if (g->step_index > step) {
          step = g->step_index;
          stats.add_impact(step, g->sim_time, r.state, Eigen::Vector3d(g->pivot_position.x, g->pivot_position.y, g->pivot_position.z), model);
          const StepRecord& s = stats.steps().back();
          std::printf("pivot walk: %5u %8.2f %9.3f %8.3f %8.3f %8.1f %9.3f %10.0f\n", s.index, s.t, stats.mean_speed(), s.xc, s.ly,
                      s.max_abs_u, step_qp.percentile(50), step_latency.percentile(50));
          std::fflush(stdout);
          step_qp.clear();
          step_latency.clear();
        }
      }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double rate = commands > 1 ? (commands - 1) / std::chrono::duration<double>(last_command - first_command).count() : 0;
    if (rejected) log::warn(rejected, " samples with non-finite values left out of the statistics");
    char extra[512];
    std::snprintf(extra, sizeof extra,
                  ",\n  \"control_rate_hz\": %.1f,\n  \"latency_us_p50\": %.1f,\n  \"latency_us_p99\": %.1f,\n"
                  "  \"latency_us_max\": %.1f,\n  \"deadline_misses\": %llu,\n  \"rejected_samples\": %llu,\n"
                  "  \"service_restarts\": %s",
                  rate, latency.percentile(50), latency.percentile(99), latency.percentile(100),
                  static_cast<unsigned long long>(deadline_misses), static_cast<unsigned long long>(rejected),
                  supervisor_restarts().c_str());
    const std::string summary = stats.summary_json(outcome, wall, extra);
    std::ofstream(std::filesystem::path(out) / "summary.json") << summary;
    std::ofstream sf(std::filesystem::path(out) / "steps.csv");
    sf << "step,t,xc,yc,lx,ly,period,length,max_abs_u,pivot_x,pivot_y,pivot_z\n";
    for (const StepRecord& s : stats.steps())
      sf << s.index << ',' << s.t << ',' << s.xc << ',' << s.yc << ',' << s.lx << ',' << s.ly << ',' << s.period << ','
         << s.length << ',' << s.max_abs_u << ',' << s.pivot.x() << ',' << s.pivot.y() << ',' << s.pivot.z() << '\n';
    std::printf("\nsummary (%s/summary.json):\n%s", out.c_str(), summary.c_str());
    if (outcome.fallen) std::printf("FELL: %s\n", outcome.fall_reason.c_str());
    return outcome.fallen ? 4 : 0;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return 1;
  }
}
