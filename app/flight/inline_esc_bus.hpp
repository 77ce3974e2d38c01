#pragma once
// The attitude group's view of a DroneCanEscBus: send() enqueues and then runs the bus's I/O cycle
// inline (non-blocking transport calls only), so one thread does both and nothing waits on another
// (--hal linux over SocketCAN, the SITL over its in-process CAN transport).
#include "irbl/hal/esc_bus.hpp"
#include "irbl/hal/linux/dronecan_esc_bus.hpp"

namespace irbl::app {

class InlineEscBus final : public hal::EscBus {
 public:
  explicit InlineEscBus(hal::DroneCanEscBus& bus) : bus_(bus) {}
  [[nodiscard]] hal::EscSendStatus send(const hal::EscCommand& cmd) override {
    const hal::EscSendStatus st = bus_.send(cmd);
    bus_.poll();
    return st;
  }
  [[nodiscard]] hal::EscTelemetry telemetry(std::uint8_t motor) const override { return bus_.telemetry(motor); }

 private:
  hal::DroneCanEscBus& bus_;
};

}  // namespace irbl::app
