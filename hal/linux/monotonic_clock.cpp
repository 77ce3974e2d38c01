#include "irbl/hal/linux/monotonic_clock.hpp"

#include <time.h>

namespace irbl::hal::linux_backend {

std::int64_t MonotonicClock::now_ns() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace irbl::hal::linux_backend
