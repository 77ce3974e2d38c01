#pragma once
// Periodic wake-up of a rate group. The linux backend sleeps with clock_nanosleep(TIMER_ABSTIME)
// on absolute deadlines (no drift); the sim backend returns at once and the stepper advances time.
#include <cstdint>

namespace irbl::hal {

struct WakeResult {
  std::int64_t deadline_ns = 0;  ///< the absolute time this cycle was due
  std::int64_t woke_ns = 0;      ///< when the thread actually ran (woke_ns - deadline_ns = jitter)
  std::uint32_t missed = 0;      ///< whole periods skipped because the previous cycle overran
};

class PeriodicWakeup {
 public:
  virtual ~PeriodicWakeup() = default;
  /// Blocks (outside the RT computation) until the next period boundary.
  virtual WakeResult wait_next() = 0;
  [[nodiscard]] virtual std::int64_t period_ns() const = 0;
};

}  // namespace irbl::hal
