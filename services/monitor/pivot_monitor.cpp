// pivot_monitor: watches a running stack over DDS (GroundTruth, GaitReference, MpcDiagnostics,
// SensorState/JointCommand for latency, ServiceStatus), prints one line per step and writes the
// run folder: summary.json, steps.csv (and with --csv the tick table recording.csv).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "GaitReference.h"
#include "GroundTruth.h"
#include "JointCommand.h"
#include "MpcDiagnostics.h"
#include "SensorState.h"
#include "ServiceStatus.h"
#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/controller/controller_config_loader.hpp"
#include "RobotState.h"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/input_pump.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/dds/tick_record.hpp"
#include "pivot/log.hpp"
#include "pivot/latency/hop_timing.hpp"
#include "pivot/sim/run_folder.hpp"
#include "pivot/sim/run_statistics.hpp"

using namespace pivot;
using Clock = std::chrono::steady_clock;

namespace {
// Restarts counted by the supervisor (pivot up writes them to $PIVOT_SUPERVISOR_STATUS).
// null when there is no supervisor or no such line.
nlohmann::ordered_json supervisor_restarts() {
  const char* path = std::getenv("PIVOT_SUPERVISOR_STATUS");
  if (!path) return nullptr;
  std::ifstream f(path);  // "state running", "restarts N", then one line per service
  for (std::string line; std::getline(f, line);) {
    std::istringstream in(line);
    std::string key;
    unsigned long long value = 0;
    if (in >> key && key == "restarts" && in >> value) return value;
  }
  return nullptr;
}
}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "monitor";
  std::string out = "run/walk";
  double seconds = 30, timeout = 60;
  bool csv = false;
  int fifo = 0;
  bool light = false;
  int domain = dds::domain_from_env(0);
  CLI::App app(
      "Watches a walk on the domain: writes DIR/steps.csv, DIR/summary.json and the per-hop latency figures; ends "
      "at a fall, after --seconds, or when the plant goes quiet for --timeout.",
      "pivot_monitor");
  app.add_option("--out", out, "run folder")->capture_default_str();
  app.add_option("--seconds", seconds, "walk time to watch [s]")->check(cli::Positive)->capture_default_str();
  app.add_option("--timeout", timeout, "give up when no GroundTruth arrives for this long [s]")
      ->check(cli::Positive)
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (default $PIVOT_DOMAIN or 0)")->check(cli::DomainId);
  app.add_flag("--csv", csv, "also the tick table DIR/recording.csv");
  app.add_option("--fifo", fifo,
                 "SCHED_FIFO priority where permitted, so a real-time stack at SCHED_FIFO does not delay the arrival stamps "
                 "of the per-hop timing (0: normal scheduler)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--light", light, "GroundTruth and ServiceStatus only (no latency, no QP figures): a lockstep run's own speed");
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  dds::install_stop_handlers();
  try {
    const BipedModel model(load_robot_parameters(resolve_config("robot.yaml")));
    const ControllerConfig cc = load_controller_config(resolve_config("controller.yaml"));
    if (fifo > 0) {
      CpuPlacement observer;
      observer.fifo_priority = fifo;
      dds::place_service(observer);
    }
    dds::Participant p(domain);
    dds::Topic t_truth(p, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
    dds::Topic t_ref(p, &pivot_msg_GaitReference_desc, "GaitReference", dds::qos::stream());
    dds::Topic t_diag(p, &pivot_msg_MpcDiagnostics_desc, "MpcDiagnostics", dds::qos::stream());
    dds::Topic t_sensor(p, &pivot_msg_SensorState_desc, "SensorState", dds::qos::stream());
    dds::Topic t_cmd(p, &pivot_msg_JointCommand_desc, "JointCommand", dds::qos::stream());
    dds::Topic t_status(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status());
    dds::Reader<pivot_msg_GroundTruth> truth(p, t_truth, dds::qos::stream_history(4096));
    // --light: GroundTruth and ServiceStatus only (a lockstep run's speed without the cost of
    // watching the chain: each extra reader is one more delivery per sample for its writer).
    std::optional<dds::Reader<pivot_msg_GaitReference>> refs;
    std::optional<dds::Reader<pivot_msg_MpcDiagnostics>> diags;
    std::optional<dds::Reader<pivot_msg_SensorState>> sensors;
    std::optional<dds::Reader<pivot_msg_JointCommand>> cmds;
    std::optional<dds::Reader<pivot_msg_RobotState>> states;
    dds::Topic t_state(p, &pivot_msg_RobotState_desc, "RobotState", dds::qos::stream());
    if (!light) {
      refs.emplace(p, t_ref, dds::qos::stream_history(4096));
      diags.emplace(p, t_diag, dds::qos::stream_history(4096));
      sensors.emplace(p, t_sensor, dds::qos::stream_history(4096));
      cmds.emplace(p, t_cmd, dds::qos::command_stream_reader(4096));
      states.emplace(p, t_state, dds::qos::stream_history(4096));
    }
    dds::Reader<pivot_msg_ServiceStatus> status(p, t_status, dds::qos::status_reader());
    dds::WaitSet ws(p);
    ws.attach(truth);
    std::filesystem::create_directories(out);
    // The tick table only if asked for: pivot walk records every topic in recording.mcap, and
    // pivot plot derives the table from it (pivot_table). A 40-minute walk wrote 1.5 GB of CSV.
    std::unique_ptr<std::ofstream> rec;
    if (csv) {
      rec = std::make_unique<std::ofstream>(std::filesystem::path(out) / "recording.csv");
      write_recording_header(*rec);
    }
    RunStatistics stats(cc.gait, 0.7);
    bool started_contact = false;  // the contact model taken from the first GroundTruth
    std::map<std::uint64_t, pivot_msg_GaitReference> ref_by_seq;
    // Constant memory for a run of any length: histogram percentiles (1 % resolution).
    // The step's end-to-end latency at the plant; the monitor's own where the plant sends no receipts.
    StreamingQuantiles step_latency(0.1, 1e8), step_latency_monitor(0.1, 1e8), step_qp(1e-4, 1e4);
    HopTiming hops;
    std::uint64_t rejected = 0;
    auto reject = [&](const char* what, std::uint64_t seq) {
      if (rejected++ < 10 || rejected % 1000 == 0) log::warn(what, " ", seq, " has non-finite values: left out (", rejected, " so far)");
    };
    std::uint64_t commands = 0, deadline_misses = 0, helper_restarts = 0;
    std::uint64_t truth_seq = 0, truth_lost = 0;  // GroundTruth sequence seen last, samples lost to this monitor
    std::uint64_t late_command_ticks = 0, receipts_dropped = 0, backup_ticks = 0;  // the plant's, from GroundTruth
    std::uint64_t source_switches = 0, damping_ticks = 0;
    double max_switch_jump = 0, max_lane_divergence = 0;
    std::string command_source;
    std::vector<unsigned> late_steps;  // steps whose impact sample was lost
    Clock::time_point first_command{}, last_command{};
    // The chain's samples in Cyclone's receive thread (listener): each arrival time is taken
    // when the sample arrives, not when this loop wakes. Source time stamps and the stages'
    // input_taken_ns give the per-hop table (pivot/latency/hop_timing.hpp).
    std::vector<pivot_msg_GaitReference> new_refs;  // handed from the listener to the loop
    auto on_chain = [&] {
      dds_sample_info_t info;
      if (light) return;
      while (auto s = sensors->take(info)) hops.sensor(s->seq, info.source_timestamp);
      while (auto s = states->take(info)) hops.state(s->sensor_seq, s->input_taken_ns, info.source_timestamp);
      while (auto r = refs->take(info)) {
        hops.reference(r->sensor_seq, r->input_taken_ns, info.source_timestamp);
        new_refs.push_back(*r);
      }
      while (auto c = cmds->take(info)) {
        const std::int64_t arrived = dds::wall_ns();
        const auto now = Clock::now();
        if (!commands++) first_command = now;
        last_command = now;
        const HopTiming::EndToEndUs us = hops.command(c->sensor_seq, c->input_taken_ns, info.source_timestamp, arrived);
        if (us.at_plant) step_latency.add(*us.at_plant);
        if (us.at_monitor) step_latency_monitor.add(*us.at_monitor);
      }
    };
    dds::InputPump chain(p, InputDelivery::Listener, on_chain);
    if (!light) {
      chain.attach(*sensors);
      chain.attach(*states);
      chain.attach(*refs);
      chain.attach(*cmds);
    }
    RunOutcome outcome;
    unsigned step = 0;
    bool started = false;
    Clock::time_point first_truth{};  // the real-time factor counts from the first sample (start-up left out)
    double first_sim_time = 0;
    const auto t0 = Clock::now();
    std::printf("pivot walk: %5s %8s %9s %8s %8s %8s %9s %10s\n", "step", "t [s]", "speed m/s", "x_c+[m]", "L_y/m", "max|u|", "QP ms p50",
                "DDS us p50");
    while (!dds::stop_requested() && outcome.sim_seconds < seconds && !outcome.fallen) {
      if (Clock::now() - t0 > std::chrono::duration<double>(timeout) && !started) {
        log::error("no GroundTruth after ", timeout, " s: is the stack up (pivot up) on domain ", domain, "?");
        return 1;
      }
      ws.wait(std::chrono::milliseconds(50));
      std::vector<pivot_msg_GaitReference> arrived_refs;
      {
        const auto lock = chain.lock();  // held briefly: the listener stamps arrival times
        arrived_refs.swap(new_refs);
      }
      for (const auto& r : arrived_refs) {
        if (!std::isfinite(r.time_to_impact) || !std::isfinite(r.xL_minus) || !std::isfinite(r.yL_minus) || !std::isfinite(r.yc_star) ||
            !std::isfinite(r.zc_dot_target)) {
          reject("GaitReference", r.sensor_seq);
          continue;
        }
        ref_by_seq[r.sensor_seq] = r;
      }
      while (auto d = diags ? diags->take() : std::nullopt) {
        if (!std::isfinite(d->solve_time_us) || d->solve_time_us < 0 || !std::isfinite(d->slack)) {
          reject("MpcDiagnostics", d->sensor_seq);
          continue;
        }
        step_qp.add(d->solve_time_us * 1e-3);
        stats.add_qp_solve(d->solve_time_us, static_cast<MpcStatus>(dds::raw_enum(d->status)), d->slack, d->yaw_limit_dropped);
      }
      while (auto st = status.take())
        if (std::string(st->name) == "plant") deadline_misses = st->deadline_misses, helper_restarts = st->helper_restarts;
      while (auto g = truth.take()) {
        if (!dds::finite_truth(*g)) {
          reject("GroundTruth", g->seq);
          continue;
        }
        // GroundTruth is a keep-last-1 stream: a monitor that falls behind loses samples. They
        // are counted, and a step whose impact sample was among them is named: its post-impact
        // state in steps.csv is that of a later tick.
        const std::uint64_t gap = truth_seq && g->seq > truth_seq + 1 ? g->seq - truth_seq - 1 : 0;
        truth_seq = g->seq;
        truth_lost += gap;
        late_command_ticks = g->late_command_ticks;
        backup_ticks = g->backup_ticks;
        source_switches = g->source_switches;
        damping_ticks = g->damping_ticks;
        max_switch_jump = g->max_switch_jump;
        max_lane_divergence = g->max_lane_divergence;
        command_source = g->command_source;
        receipts_dropped = g->command_receipts_dropped;
        if (!light && g->command_receipt_count) {  // the plant's own reception stamps (pivot::PlantStage)
          const auto lock = chain.lock();
          for (const CommandReceipt& c : dds::command_receipts(*g))
            if (const auto us = hops.plant_received(c.sensor_seq, c.received_ns)) step_latency.add(*us);
        }
        if (!started) {
          first_truth = Clock::now();
          first_sim_time = g->sim_time;
        }
        started = true;
        const auto ref = ref_by_seq.find(g->seq);
        const TickRecord r = dds::tick_record(*g, ref != ref_by_seq.end() ? &ref->second : nullptr, model);
        while (!ref_by_seq.empty() && ref_by_seq.begin()->first + 100 < g->seq) ref_by_seq.erase(ref_by_seq.begin());
        if (!started_contact)
          stats.set_contact(std::string(g->contact_model, strnlen(g->contact_model, sizeof g->contact_model))), started_contact = true;
        stats.add_tick(r);
        if (rec) write_recording_row(*rec, r);
        outcome = {g->step_index, g->sim_time, static_cast<bool>(g->fallen), g->fall_reason, g->clamped_commands};
        if (g->step_index > step) {
          if (gap > 0) {
            late_steps.push_back(g->step_index);
            log::warn("step ", g->step_index, ": its impact came while ", gap,
                      " GroundTruth samples were lost; its post-impact state is recorded up to ", gap, " ticks late");
          }
          step = g->step_index;
          stats.add_impact(step, g->sim_time, r.state, Eigen::Vector3d(g->pivot_position.x, g->pivot_position.y, g->pivot_position.z),
                           model);
          const StepRecord& s = stats.steps().back();
          std::printf("pivot walk: %5u %8.2f %9.3f %8.3f %8.3f %8.1f %9.3f %10.0f\n", s.index, s.t, stats.mean_speed(), s.xc, s.ly,
                      s.max_abs_u, step_qp.percentile(50), [&] {
                        const auto lock = chain.lock();
                        const double p50 = (step_latency.count() ? step_latency : step_latency_monitor).percentile(50);
                        step_latency.clear();
                        step_latency_monitor.clear();
                        return p50;
                      }());
          std::fflush(stdout);
          step_qp.clear();
        }
      }
    }
    const auto lock = chain.lock();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double running_wall = started ? std::chrono::duration<double>(Clock::now() - first_truth).count() : 0;
    const double rate = commands > 1 ? (commands - 1) / std::chrono::duration<double>(last_command - first_command).count() : 0;
    if (rejected) log::warn(rejected, " samples with non-finite values left out of the statistics");
    // End to end where the command is used: the plant's own reception stamps; a plant that
    // sends none (waitset delivery, hardware without them) leaves this observer's.
    const bool at_plant = hops.row(HopTiming::EndToEnd).count() > 0;
    const StreamingQuantiles& e2e = hops.row(at_plant ? HopTiming::EndToEnd : HopTiming::EndToEndMonitor);
    nlohmann::ordered_json extra = {
        {"control_rate_hz", rate},
        {"latency_us_p50", e2e.percentile(50)},
        {"latency_us_p99", e2e.percentile(99)},
        {"latency_us_max", e2e.percentile(100)},
        {"latency_measured_at", at_plant ? "plant" : "monitor"},
        {"deadline_misses", deadline_misses},
        {"late_command_ticks", late_command_ticks},
        {"command_receipts_dropped", receipts_dropped},
        {"rejected_samples", rejected},
        {"service_restarts", supervisor_restarts()},
        {"plant_helper_restarts", helper_restarts},  // the plant's command relay started again
        // real_time_factor counts the start-up (from this monitor's start); this one from the first sample on.
        {"running_real_time_factor", running_wall > 0 ? (outcome.sim_seconds - first_sim_time) / running_wall : 0},
        {"backup_ticks", backup_ticks},
        {"damping_ticks", damping_ticks},
        {"source_switches", source_switches},
        {"command_source", command_source},  // a writer-declared name: escaped by the writer
        {"max_switch_jump_nm", max_switch_jump},
        {"max_lane_divergence_nm", max_lane_divergence},
        {"ground_truth_lost", truth_lost},
        {"late_steps", late_steps},
    };
    nlohmann::ordered_json& hops_us = extra["hops_us"] = nlohmann::ordered_json::object();
    for (int r = 0; r < HopTiming::kRows; ++r) {
      const StreamingQuantiles& q = hops.row(static_cast<HopTiming::Row>(r));
      hops_us[HopTiming::row_key(static_cast<HopTiming::Row>(r))] = {
          {"p50", q.percentile(50)}, {"p99", q.percentile(99)}, {"max", q.percentile(100)}, {"count", q.count()}};
    }
    {  // the end-to-end histogram (pivot bench and pivot walk draw it)
      std::ofstream h(std::filesystem::path(out) / "latency_histogram.csv");
      h << "lower_us,upper_us,count\n";
      e2e.for_each_bin([&](double lo, double hi, std::uint64_t n) { h << lo << ',' << hi << ',' << n << '\n'; });
    }
    std::printf("\nper hop [us]      %10s %10s %10s\n", "p50", "p99", "max");
    for (int r = 0; r < HopTiming::kRows; ++r) {
      const StreamingQuantiles& q = hops.row(static_cast<HopTiming::Row>(r));
      std::printf("  %-22s %8.1f %10.1f %10.1f\n", HopTiming::row_name(static_cast<HopTiming::Row>(r)), q.percentile(50), q.percentile(99),
                  q.percentile(100));
    }
    std::printf("deadline misses (plant): %llu in %.1f s of wall time (%.1f per minute; this machine's own floor: pivot_jitter)\n",
                static_cast<unsigned long long>(deadline_misses), wall, wall > 0 ? deadline_misses * 60.0 / wall : 0.0);
    std::printf("late commands (plant): %llu ticks stepped before the answer to the previous sample arrived\n",
                static_cast<unsigned long long>(late_command_ticks));
    std::printf("backup ticks (plant): %llu ticks served from the plant's other core (its own core was late)\n",
                static_cast<unsigned long long>(backup_ticks));
    std::printf(
        "command source (plant): %s at the end, %llu switches (largest torque jump %.3f N m, lanes differ by at most %.3f N m), "
        "%llu damping ticks\n",
        command_source.empty() ? "none" : command_source.c_str(), static_cast<unsigned long long>(source_switches), max_switch_jump,
        max_lane_divergence, static_cast<unsigned long long>(damping_ticks));
    const RunFolder folder(out);
    const std::string summary = folder.write_summary(stats, outcome, wall, extra);
    folder.write_steps(stats.steps());
    std::printf("\nsummary (%s/summary.json):\n%s", out.c_str(), summary.c_str());
    if (outcome.fallen) std::printf("FELL: %s\n", outcome.fall_reason.c_str());
    return outcome.fallen ? 4 : 0;
  } catch (const std::exception& e) {
    log::error("fatal: ", e.what());
    return 1;
  }
}
