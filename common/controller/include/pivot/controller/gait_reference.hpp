#pragma once
// The planner's output for one sensor sample as the library sees it (the IDL GaitReference
// without DDS; converted by pivot/dds/convert.hpp): the plan of the current step, [PA eq. 20] [PA eq. 21] [PA eq. 22] [PA eq. 23] [PA eq. 24] [PA eq. 25] [PA eq. 26] [PA eq. 27] [PA eq. 28] [PA eq. 29] [PA eq. 30]
// and [PA eq. 34], and the gait parameters in force.
#include <cstdint>

#include "pivot/controller/gait_parameters.hpp"
#include "pivot/controller/gait_planner.hpp"
#include "pivot/model/stance_frame.hpp"

namespace pivot {

struct GaitReferenceSample {
  std::uint64_t sensor_seq = 0;  // the RobotState.sensor_seq it was computed from
  std::int64_t stamp_ns = 0;
  std::uint32_t step_index = 0;
  Leg stance = Leg::Right;
  GaitPlan plan;  // plan.valid is true for a received reference
  GaitParameters params;
  StepStart start;  // the step's start (plan_step's input besides the state and the parameters)
};

}  // namespace pivot
