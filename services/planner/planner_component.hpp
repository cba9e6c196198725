#pragma once
// The planner as a component: its command-line spec and its body (RobotState -> GaitReference), run by its own
// program (pivot_planner) or beside the other controller stages in one process (pivot_chain).
// The body returns when the stop flag is set (dds::stop_requested) or --max-seconds pass.
#include "pivot/dds/service.hpp"

namespace pivot::services {

const dds::ServiceSpec& planner_spec();
int run_planner(const dds::ServiceArgs& args);

}  // namespace pivot::services
