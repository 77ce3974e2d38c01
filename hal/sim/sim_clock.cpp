#include "irbl/hal/sim/sim_clock.hpp"

namespace irbl::hal::sim {

bool SimClock::advance(std::int64_t dt_ns) {
  if (dt_ns < 0) return false;
  now_ns_ += dt_ns;
  return true;
}

}  // namespace irbl::hal::sim
