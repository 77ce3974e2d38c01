// Out-of-tree consumer of the installed package: links irbl::core and runs its self-check.
#include <cstdio>

#include "irbl/config/capacities.hpp"
#include "irbl/support/self_check.hpp"

int main() {
  const irbl::SelfCheckReport r = irbl::run_core_self_check();
  std::printf("consumer: %u checks, %u failed, kMaxNeighbours=%zu\n", r.checks_run, r.checks_failed,
              irbl::cap::kMaxNeighbours);
  return r.ok() && r.checks_run > 0 ? 0 : 1;
}
