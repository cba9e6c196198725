#pragma once
// One row of a run's tick table (pivot/sim/run_statistics.hpp: recording.csv, the input of
// pivot plot) from the GroundTruth of a tick and the GaitReference of the same sample: what
// the monitor computes live and pivot_table computes from a recording, in one place.
#include "GaitReference.h"
#include "GroundTruth.h"
#include "pivot/sim/walking_simulation.hpp"

namespace pivot::dds {

// Every number of the sample is finite (a sample the statistics can use).
bool finite_truth(const pivot_msg_GroundTruth& g);
// `ref` may be null (no reference for this sample).
TickRecord tick_record(const pivot_msg_GroundTruth& g, const pivot_msg_GaitReference* ref, const BipedModel& model);

}  // namespace pivot::dds
