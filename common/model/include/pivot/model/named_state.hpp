#pragma once
// A named initial state: the stance leg and (q, qd) in its stance frame at the world origin
// (deploy/config/initial_states.yaml).
#include <map>
#include <string>

#include "pivot/model/body_states.hpp"
#include "pivot/model/stance_frame.hpp"

namespace pivot {

struct InitialState {
  std::string name;
  Leg stance = Leg::Right;
  CanonicalState state;
  bool solved = false;  // true if (q, qd) came from post-impact targets through the solver
};
using InitialStates = std::map<std::string, InitialState>;

}  // namespace pivot
