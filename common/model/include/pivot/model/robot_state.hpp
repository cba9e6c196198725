#pragma once
// The estimator's output as the library sees it (the IDL RobotState without DDS; converted by
// pivot/dds/convert.hpp): the paper's state (q, qd) in the stance frame of the current step.
#include <cstdint>

#include "pivot/model/types.hpp"
#include "pivot/model/stance_frame.hpp"

namespace pivot {

using StateVector = Eigen::Matrix<double, kNumQ, 1>;

struct RobotStateSample {
  std::uint64_t sensor_seq = 0;  // the sensor sample it was computed from
  std::int64_t stamp_ns = 0;     // that sample's stamp
  Leg stance = Leg::Right;
  std::uint32_t step_index = 0;
  StateVector q = StateVector::Zero(), qd = StateVector::Zero();
  StateVector q_std = StateVector::Zero(), qd_std = StateVector::Zero();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // relative to the pivot, stance frame [m]
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  // about the pivot [kg m^2/s]
  bool valid = false;
};

}  // namespace pivot
