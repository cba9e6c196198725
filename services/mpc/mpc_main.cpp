// pivot_mpc: the mpc component in a process of its own.
#include "mpc_component.hpp"

int main(int argc, char** argv) { return pivot::dds::service_main(argc, argv, pivot::services::mpc_spec(), pivot::services::run_mpc); }
