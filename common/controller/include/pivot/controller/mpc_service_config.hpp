#pragma once
// The MPC service's configuration file (deploy/config/mpc.yaml): its
// command writer (ownership strength, liveliness lease), the reference timeout, the
// safe damping command and the controller it runs.
#include <cstdint>
#include <string>

#include "pivot/config/service_section.hpp"
#include "pivot/controller/state_reference_join.hpp"
#include "pivot/controller/walking_controller.hpp"

namespace pivot {

struct MpcServiceConfig {
  ServiceSection service;            // name "mpc" unless the file says otherwise
  std::string robot;                 // resolved path
  ControllerConfig controller;       // async_qp from this file overrides controller.yaml
  std::string controller_file;       // the controller file (service_controller: $PIVOT_CONTROLLER or `controller:`)
  double reference_timeout_s = 0.5;  // a state without its GaitReference this long: damping
  // same_sample: each state waits for the reference of its own sensor sample (the planner on the
  // critical path); step_start: the earliest reference of the state's step, from which the MPC
  // evaluates the plan of its own sample (the same math, the planner off the path but at a
  // step's first sample); previous_sample: within a step, the reference of the sample before
  // (pivot/controller/state_reference_join.hpp). $PIVOT_REFERENCE_PAIRING overrides the file.
  ReferencePairing reference_pairing = ReferencePairing::SameSample;
  double damping_gain = 10.0;  // of the safe damping command [N m s/rad]
  std::int32_t ownership_strength = 10;
  double liveliness_lease_s = 0.02;
  // Each command whose state has the swing foot reaching the ground within this long also
  // carries the answer anticipated for the impact's sample (pivot/controller/impact_anticipation.hpp); 0: off.
  double impact_anticipation_s = 0.005;
};

MpcServiceConfig load_mpc_service_config(const std::string& path);
ReferencePairing parse_reference_pairing(const std::string& text);  // throws std::invalid_argument
const char* reference_pairing_name(ReferencePairing p);

}  // namespace pivot
