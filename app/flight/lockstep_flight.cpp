#include "lockstep_flight.hpp"

#include <cstdint>
#include <limits>

#include "irbl/config/rate_groups.hpp"

namespace irbl::app {

std::string wire_lockstep(hal::sim::LockstepExecutive& exec, FlightBackend& backend, FlightStack& stack,
                          FaultInjector& injector) {
  const std::int64_t tick = rates::group(rates::GroupId::kAttitude).period_ns;
  const int g_faults = exec.add_group({"faults", tick, 0, 0, -1});
  if (g_faults < 0 || !exec.add_task(g_faults, injector, "faults", 1, 0)) return "the fault group was refused";
  if (!backend.add_lockstep_tasks(exec)) return std::string("backend ") + backend.name() + " cannot run in lockstep";
  if (!stack.wire(exec)) return "the flight groups were refused";
  const auto at = [&](double s) { return injector.start_ns() + static_cast<std::int64_t>(s * 1e9); };
  for (const FaultSpec& f : injector.faults()) {
    if (f.kind != FaultKind::kOverrun) continue;
    const int g = stack.group_index(f.group);
    if (g < 0) return "--fault " + f.text + ": no rate group " + f.group;
    const auto group = static_cast<std::size_t>(g);
    const std::int64_t cost = static_cast<std::int64_t>(f.rate * static_cast<double>(exec.group_perf(group).period_ns()));
    const std::int64_t until = f.duration_s < 0 ? std::numeric_limits<std::int64_t>::max() : at(f.start_s + f.duration_s);
    if (!exec.inject_overrun(group, at(f.start_s), until, cost)) return "--fault " + f.text + ": refused";
  }
  return {};
}

}  // namespace irbl::app
