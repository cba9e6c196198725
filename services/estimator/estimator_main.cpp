// pivot_estimator: the estimator component in a process of its own.
#include "estimator_component.hpp"

int main(int argc, char** argv) {
  return pivot::dds::service_main(argc, argv, pivot::services::estimator_spec(), pivot::services::run_estimator);
}
