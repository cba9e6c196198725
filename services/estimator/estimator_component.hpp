#pragma once
// The estimator as a component: its command-line spec and its body (SensorState -> RobotState), run by its own
// program (pivot_estimator) or beside the other controller stages in one process (pivot_chain).
// The body returns when the stop flag is set (dds::stop_requested) or --max-seconds pass.
#include "pivot/dds/service.hpp"

namespace pivot::services {

const dds::ServiceSpec& estimator_spec();
int run_estimator(const dds::ServiceArgs& args);

}  // namespace pivot::services
