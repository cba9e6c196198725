// pivot_chain: the controller stages -- estimator, planner, MPC -- as components of one process
// (docs/performance.md, composition). Each component is the same body its own program runs
// (services/<stage>/<stage>_component.hpp): its own participant, readers, writers, ServiceStatus
// and log name, so every topic stays tappable and any stage can still be replaced by a process
// of its own. Cyclone delivers between participants of one process without the network: with
// listener delivery a SensorState runs estimator, planner and MPC in the one receive thread that
// took it, where separate processes wake a thread in each.
//
// Placement: Cyclone runs one set of receive threads per domain in a process, created with the
// first participant and inheriting that thread's cores and priority; with listener delivery the
// chain's handlers run in them. So the main thread takes the MPC's placement (the chain's
// last and highest stage) and creates the domain's first participant before any component
// starts; each component's own thread then takes its own placement, as its process would.
//
// A component that fails stops the others and the process exits with its code (2 usage, 3
// configuration, 1 other), so the supervisor restarts the chain as one unit.
//
// DDS Security: Cyclone 0.10.2 checks a topic's creation against the permissions of the first
// participant of the process's domain, not of the participant creating it (measured: with the
// estimator's participant created first, the planner's GaitReference is refused; with the
// planner's first, the estimator may create GaitReference, which its own permissions do not
// grant). So a secured chain is one identity, `chain` (or `chain-b`), holding its components'
// grants (deploy/launch/topics.yaml; Security.TheComposedChainWalksAsOneIdentity): the process
// is the unit of authority, as it is the unit of restart.
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "estimator_component.hpp"
#include "mpc_component.hpp"
#include "planner_component.hpp"
#include "pivot/controller/mpc_service_config.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/fault_switch.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/log.hpp"

using namespace pivot;

namespace {

struct Component {
  const dds::ServiceSpec& spec;
  int (*run)(const dds::ServiceArgs&);
  std::string config;  // --<name>-config, else the component's default
};

}  // namespace

int main(int argc, char** argv) {
  log::service_name() = "chain";
  dds::install_stop_handlers();
  if (dds::install_fault_switch())
    log::warn("fault injection armed ($PIVOT_FAULT_INJECTION=1): SIGUSR1 toggles garbage answers, SIGUSR2 mute");
  std::vector<Component> components{{services::estimator_spec(), services::run_estimator, ""},
                                    {services::planner_spec(), services::run_planner, ""},
                                    {services::mpc_spec(), services::run_mpc, ""}};
  CLI::App app(
      "Estimator, planner and MPC as components of one process (each with its own DDS participant, ServiceStatus and log name); "
      "with DDS Security as the one identity $PIVOT_IDENTITY (chain, chain-b).",
      "pivot_chain");
  dds::ServiceArgs given;  // --domain, --max-seconds: given to every component
  bool insecure = false;
  app.add_option("--domain", given.domain, "DDS domain id (overrides the configs)")->check(cli::DomainId);
  app.add_option("--max-seconds", given.max_seconds, "run for at most this long (0: until stopped)")->check(cli::NonNegative);
  app.add_flag("--insecure", insecure, "DDS Security off for this process (it warns)");
  for (Component& c : components)
    app.add_option("--" + c.spec.name + "-config", c.config,
                   "the " + c.spec.name + "'s YAML file (default deploy/config/" + c.spec.default_config + ")");
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  if (insecure) setenv("PIVOT_INSECURE", "1", 1);  // pivot/dds/security.hpp
  // Under DDS Security every participant of the process is the one identity $PIVOT_IDENTITY
  // (`chain`, or `chain-b` on lane b): Cyclone checks a topic's creation against a process's
  // first participant, so the identity holds its components' grants (deploy/launch/topics.yaml),
  // each heartbeat still in its component's partition.
  std::vector<dds::ServiceArgs> args;
  for (const Component& c : components) {
    dds::ServiceArgs a = given;
    a.config = resolve_config(c.config.empty() ? c.spec.default_config : c.config);
    args.push_back(a);
  }
  // The domain's receive threads, with the MPC's placement (above).
  std::optional<dds::Participant> first;
  const int started = cli::run_body("pivot_chain", [&] {
    const MpcServiceConfig mpc = load_mpc_service_config(args[2].config);
    dds::place_service(mpc.service.placement, FifoAt::Later);  // each component enters SCHED_FIFO once started
    first.emplace(dds::domain_from_env(args[2].domain.value_or(mpc.service.domain)));
    return 0;
  });
  if (started != 0) return started;
  std::mutex m;
  int code = 0;
  std::string first_failed;
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < components.size(); ++k)
    threads.emplace_back([&, k] {
      const Component& c = components[k];
      const log::ScopedThreadName name(c.spec.name);
      const int rc = dds::run_service_body(c.spec, c.run, args[k]);
      if (rc != 0 || !dds::stop_requested()) {  // failed, or returned on its own (--max-seconds): stop the others
        std::lock_guard<std::mutex> l(m);
        if (rc != 0 && code == 0) code = rc, first_failed = c.spec.name;
        dds::request_stop();
      }
    });
  log::info("running estimator, planner and MPC as components of one process (pid ", ::getpid(), ")");
  for (std::thread& t : threads) t.join();
  if (code != 0)
    log::error("stopped: the ", first_failed, " failed (exit status ", code, ")");
  else
    log::info("stopped");
  return code;
}
