#pragma once
#include "irbl/hal/clock.hpp"

namespace irbl::hal::linux_backend {

/// CLOCK_MONOTONIC (vDSO: no syscall on x86-64 and aarch64).
class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override;
};

}  // namespace irbl::hal::linux_backend
