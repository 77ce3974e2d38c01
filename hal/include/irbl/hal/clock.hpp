#pragma once
// Monotonic time source of a HAL backend. Nanoseconds since an arbitrary epoch, never going back.
// The linux backend reads CLOCK_MONOTONIC; the sim and replay backends advance it themselves, so
// the same executive runs in real time, faster than real time, or at capture time.
#include <cstdint>

namespace irbl::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual std::int64_t now_ns() const = 0;
};

}  // namespace irbl::hal
