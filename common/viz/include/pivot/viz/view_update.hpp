#pragma once
// What the live view (pivot view) draws besides the 3D scene, as one JSON message per frame
// (channel /pivot/view of the bridge): the step counter, speed and sim time, the applied
// torques with their limit, the angular-momentum LIP state of Fig. 2 (x_c, L_y/m sagittal;
// y_c, L_x/m lateral; [PA eq. 1]), the services' table (service_table.hpp) and which writer
// drives the joints (GroundTruth.command_source), and the COM and the stance foot in the world
// (the page draws the COM's ground projection and a footprint per step). Pure.
#include <map>
#include <string>

#include "pivot/plant/ground_truth.hpp"

namespace pivot::viz {

struct ServiceView {
  std::string state;  // READY, RUNNING, DEGRADED, STOPPING, ...
  double loop_rate_hz = 0;
  unsigned long long rejected = 0, inputs_lost = 0, fallbacks = 0, source_switches = 0;
  std::string last_error;
  double age_s = 0;  // since its last heartbeat
  int pid = 0;
  double uptime_s = 0;
  unsigned long long restarts = 0;         // new processes under this name (service_table.hpp)
  unsigned long long helper_restarts = 0;  // its own helpers it started again (ServiceStatus.helper_restarts)
  double since_restart_s = -1;             // since the newest restart; -1: none
};

extern const char* const kViewSchemaName;  // "pivot.View"
const std::string& view_json_schema();
std::string view_json(const GroundTruthSample& g, double total_mass, double torque_limit,
                      const std::map<std::string, ServiceView>& services);

}  // namespace pivot::viz
