// pivot_planner: the planner component in a process of its own.
#include "planner_component.hpp"

int main(int argc, char** argv) {
  return pivot::dds::service_main(argc, argv, pivot::services::planner_spec(), pivot::services::run_planner);
}
