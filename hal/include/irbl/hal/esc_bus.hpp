#pragma once
// ESC bus: per-motor commands out, telemetry in. The RT attitude group only enqueues; the backend
// (SocketCAN, sim) does the I/O. A command older than its deadline is dropped, never sent late.
#include <array>
#include <cstdint>

#include "irbl/config/capacities.hpp"

namespace irbl::hal {

struct EscCommand {
  std::int64_t stamp_ns = 0;
  std::int64_t deadline_ns = 0;         ///< drop if not on the bus by then
  std::uint8_t motor_count = 0;
  std::array<float, cap::kMaxMotors> throttle{};  ///< 0..1 per motor
};

struct EscTelemetry {
  std::int64_t stamp_ns = 0;  ///< 0 when this motor has never reported
  float rpm = 0, voltage = 0, current = 0, temperature_c = 0;
  std::uint32_t error_count = 0;
};

enum class EscSendStatus : std::uint8_t { kQueued = 0, kQueueFull, kStale, kBusDown };

class EscBus {
 public:
  virtual ~EscBus() = default;
  [[nodiscard]] virtual EscSendStatus send(const EscCommand& cmd) = 0;
  [[nodiscard]] virtual EscTelemetry telemetry(std::uint8_t motor) const = 0;
};

}  // namespace irbl::hal
