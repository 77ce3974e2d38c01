#pragma once
// The lockstep wiring of irbl-flight --hal sim --lockstep and of the failsafe tests: on one
// LockstepExecutive, the fault injector's group, then the backend's world (physics, sensors), then
// the flight stack's four groups in the table's order, so at each instant faults switch first, the
// world moves, and the flight code sees it; then the --fault overruns.
#include <string>

#include "fault_injector.hpp"
#include "flight_backend.hpp"
#include "flight_stack.hpp"
#include "irbl/hal/sim/lockstep_executive.hpp"

namespace irbl::app {

/// Empty on success, else what failed. `injector` holds the faults and the start time.
std::string wire_lockstep(hal::sim::LockstepExecutive& exec, FlightBackend& backend, FlightStack& stack,
                          FaultInjector& injector);

}  // namespace irbl::app
