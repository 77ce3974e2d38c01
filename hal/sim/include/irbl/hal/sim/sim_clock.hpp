#pragma once
#include "irbl/hal/clock.hpp"

namespace irbl::hal::sim {

/// Simulated time: advanced by the simulator's stepper, never by the wall clock, so a run is
/// deterministic and can go faster than real time.
class SimClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override { return now_ns_; }
  /// Moves time forward by dt_ns (negative steps are refused: the clock is monotonic).
  bool advance(std::int64_t dt_ns);

 private:
  std::int64_t now_ns_ = 0;
};

}  // namespace irbl::hal::sim
