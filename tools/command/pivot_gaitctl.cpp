// pivot_gaitctl: change the gait of a running stack (pivot gait --speed V, or any gait
// parameter). Reads the parameters in force from the planner's GaitReference, writes the
// changed set on GaitParametersCommand, then waits until a GaitReference carries it.
// Exit: 0 in force, 2 bad command line, 3 no planner on the domain, 4 refused by the planner.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "GaitReference.h"
#include "ServiceStatus.h"
#include "pivot/config/yaml_reader.hpp"
#include "pivot/controller/gait_command_line.hpp"
#include "pivot/controller/gait_speed.hpp"
#include "pivot/cli/command_line.hpp"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/model/robot_parameters_config.hpp"

using namespace pivot;
using Clock = std::chrono::steady_clock;

namespace {
bool same(const GaitParameters& a, const GaitParameters& b) {
  const double x[] = {a.z0, a.x_star, a.yc_d, a.Ly_star, a.Ly_minus, a.Lx_d, a.rho, a.zs_max, a.u_max};
  const double y[] = {b.z0, b.x_star, b.yc_d, b.Ly_star, b.Ly_minus, b.Lx_d, b.rho, b.zs_max, b.u_max};
  for (int i = 0; i < 9; ++i)
    if (std::abs(x[i] - y[i]) > 1e-12 * (1 + std::abs(x[i]))) return false;
  return true;
}
void print(const char* what, const GaitParameters& g, double gravity) {
  std::printf("%s: L_y* %.4f  L_y- %.4f  x* %.3f  z0 %.3f  y_c^d %.3f  L_x^d %.3f  rho %.3f  zs_max %.3f  (LIP speed %.3f m/s)\n", what,
              g.Ly_star, g.Ly_minus, g.x_star, g.z0, g.yc_d, g.Lx_d, g.rho, g.zs_max, lip_speed(g, gravity));
}
}  // namespace

int main(int argc, char** argv) {
  int domain = dds::domain_from_env(0);
  double wait_s = 5;
  std::vector<std::string> words;
  CLI::App app("Changes the gait parameters of the running planner (GaitParametersCommand) and waits until they are in force.",
               "pivot_gaitctl");
  app.add_option("--domain", domain, "DDS domain id (default $PIVOT_DOMAIN or 0)")->check(cli::DomainId);
  app.add_option("--wait", wait_s, "wait this long for the stack [s]")->check(cli::Positive)->capture_default_str();
  app.allow_extras();  // the command's own words (gait_command_usage())
  app.footer("COMMAND: " + gait_command_usage());
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  words = app.remaining();

  try {
    const double gravity = load_robot_parameters(resolve_config("robot.yaml")).gravity;
    // The command line is checked against the defaults before any DDS work.
    try {
      parse_gait_command(words, GaitParameters{}, gravity);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "pivot gait: %s\nusage: pivot gait %s\n", e.what(), gait_command_usage().c_str());
      return 2;
    }
    dds::ensure_loopback_config();
    dds::Participant p(domain);
    dds::Topic t_ref(p, &pivot_msg_GaitReference_desc, "GaitReference", dds::qos::stream());
    dds::Topic t_params(p, &pivot_msg_GaitParameters_desc, "GaitParametersCommand", dds::qos::command());
    dds::Topic t_status(p, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status());
    dds::Reader<pivot_msg_GaitReference> refs(p, t_ref, dds::qos::stream_history(4));
    dds::Reader<pivot_msg_ServiceStatus> status(p, t_status, dds::qos::status_reader());
    dds::Writer<pivot_msg_GaitParameters> writer(p, t_params, dds::qos::command());
    // The parameters in force: the planner's newest GaitReference.
    std::optional<GaitParameters> in_force;
    const auto deadline = Clock::now() + std::chrono::duration<double>(wait_s);
    while (!in_force && Clock::now() < deadline) {
      while (auto r = refs.take()) in_force = dds::from_msg(r->params, GaitParameters{});
      if (!in_force) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    while (writer.matched() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!in_force || writer.matched() == 0) {
      std::fprintf(stderr, "pivot gait: no planner %s on domain %d within %.0f s (is the stack walking? pivot up)\n",
                   in_force ? "reads GaitParametersCommand" : "publishes GaitReference", domain, wait_s);
      return 3;
    }
    GaitParameters next;
    try {
      next = parse_gait_command(words, *in_force, gravity);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "pivot gait: %s\n", e.what());
      return 2;
    }
    print("in force", *in_force, gravity);
    print("sending ", next, gravity);
    std::uint64_t rejected_before = 0;
    while (auto s = status.take())
      if (std::string(s->name) == "planner") rejected_before = s->rejected;
    writer.write(dds::to_msg(next));
    if (dds_wait_for_acks(writer.get(), DDS_SECS(2)) != DDS_RETCODE_OK) {
      std::fprintf(stderr, "pivot gait: the planner did not acknowledge the command within 2 s\n");
      return 3;
    }
    const auto watch_end = Clock::now() + std::chrono::seconds(3);
    while (Clock::now() < watch_end) {
      while (auto r = refs.take())
        if (same(dds::from_msg(r->params, GaitParameters{}), next)) {
          std::printf("pivot gait: in force from step %u on domain %d\n", r->step_index, domain);
          return 0;
        }
      while (auto s = status.take())
        if (std::string(s->name) == "planner" && s->rejected > rejected_before &&
            std::string(s->last_error).find("gait parameters") != std::string::npos) {
          std::fprintf(stderr, "pivot gait: refused by the planner: %s\n", s->last_error);
          return 4;
        }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::fprintf(stderr, "pivot gait: sent, but no GaitReference carried the new parameters within 3 s\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pivot gait: %s\n", e.what());
    return 1;
  }
}
