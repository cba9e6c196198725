#pragma once
// deploy/config/initial_states.yaml, beside the solver that realises its post-impact targets.
#include <string>

#include "pivot/config/yaml_reader.hpp"
#include "pivot/initial_state/initial_state.hpp"
#include "pivot/model/named_state.hpp"

namespace pivot {

// Entries either give q and qd directly or post-impact targets (solved with Ipopt).
InitialStates load_initial_states(const YamlReader& r, const BipedModel& model);
InitialStates load_initial_states(const std::string& path, const BipedModel& model);

}  // namespace pivot
