#pragma once
// The raw-frame transport under the DroneCAN ESC bus: a SocketCAN CAN_RAW socket on a real kernel
// (socketcan_transport.hpp), an in-process loopback fake in the tests. The bus logic above it
// (queueing, deadlines, confirmations, reassembly, telemetry, faults) is the same for both.
// Every call is non-blocking; only the bus's I/O poll calls it, never the RT group.
#include <cstdint>

#include "irbl/hal/can_frame.hpp"

namespace irbl::hal {

enum class CanIoStatus : std::uint8_t {
  kOk = 0,
  kWouldBlock,  ///< EAGAIN / ENOBUFS: kernel queue full or nothing to read; retry next cycle
  kDown,        ///< ENETDOWN / ENODEV / ENXIO: the interface went away or down
  kError,       ///< anything else (counted)
};

/// Controller state reported by error frames (Linux can.rst, CAN_RAW_ERR_FILTER; sec. C of the spec).
struct CanBusErrors {
  bool tx_timeout = false;
  bool error_passive = false;
  bool bus_off = false;
  bool restarted = false;
  [[nodiscard]] bool any() const { return tx_timeout || error_passive || bus_off || restarted; }
};

/// What one read() returns.
struct CanRxEvent {
  enum class Kind : std::uint8_t { kFrame, kTxConfirm, kBusError } kind = Kind::kFrame;
  CanFrame frame;      ///< kFrame / kTxConfirm (our own frame echoed back after it went out)
  CanBusErrors errors; ///< kBusError
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  /// (Re)opens; kDown when the interface does not exist or is down.
  virtual CanIoStatus open() = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual bool is_open() const = 0;
  /// Administrative + operational state of the interface (IFF_UP and IFF_RUNNING).
  [[nodiscard]] virtual bool link_up() = 0;
  virtual CanIoStatus write(const CanFrame& f) = 0;
  /// One event, or kWouldBlock when none is pending.
  virtual CanIoStatus read(CanRxEvent& ev) = 0;
  /// Monotonic time the bus logic uses for stamps and deadlines (ns).
  [[nodiscard]] virtual std::int64_t now_ns() const = 0;
};

}  // namespace irbl::hal
