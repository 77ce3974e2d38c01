#pragma once
// DroneCAN ESC bus: EscBus over a CanTransport (SocketCAN on Linux, a loopback fake in tests).
//
// Threads (the choice): the RT attitude group calls send(), which only encodes the RawCommand
// (pure) and pushes it into a wait-free SPSC queue: no syscall, lock or allocation. An I/O poll,
// poll(), does every syscall: it runs in its own thread (the flight binary's CAN I/O thread at
// 2 kHz, or woken by the socket) or, if a platform prefers one thread, right after send() in the
// same thread, since every transport call is non-blocking. The poll moves commands into a
// priority TX queue with per-command deadlines (stale commands are dropped, never sent late),
// keeps at most `max_in_flight` frames in the kernel until their own echo (CAN_RAW_RECV_OWN_MSGS,
// MSG_CONFIRM) confirms them, treats EAGAIN/ENOBUFS as "retry next cycle" (counted; a newer
// command arriving first supersedes the refused one: motor commands are state), reads Status
// and NodeStatus through the reassembler, watches error frames (bus-off, error-passive, TX
// timeout), detects the interface going down and re-opens it. Telemetry goes back to the RT side
// through a triple buffer. (Pattern: ArduPilot AP_HAL_Linux CANSocketIface, spec sec. C.)
//
// Accounting: every command handed to send() ends in exactly one of: rejected at send() (queue
// full / stale / bus down), sent (all frames written; then confirmed or not), dropped stale in the
// queue, superseded in the queue by a newer command before its first frame went out, dropped
// because the bus went down, or failed by a write error. stats() has the counts.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "irbl/config/capacities.hpp"
#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/reassembler.hpp"
#include "irbl/hal/esc_bus.hpp"
#include "irbl/hal/linux/can_transport.hpp"
#include "irbl/hal/linux/can_tx_queue.hpp"
#include "irbl/hal/linux/latency_histogram.hpp"
#include "irbl/support/ring_buffer.hpp"
#include "irbl/support/spsc_queue.hpp"
#include "irbl/support/triple_buffer.hpp"

namespace irbl::hal {

struct DroneCanEscBusConfig {
  std::uint8_t node_id = 10;     ///< our node ID (the spec's RawCommand vectors use 10, sec. B3)
  std::uint8_t priority = 16;    ///< RawCommand priority (the spec's vectors use 16)
  std::uint8_t motor_count = 4;  ///< at most cap::kMaxMotors, else config_error()
  /// RawCommand slot of motor i, the index its ESC reports in Status (sec. B1-B3): an airframe's
  /// motor order need not be its ESCs'. Unique and < 20 over the motors in use, else config_error().
  std::array<std::uint8_t, cap::kMaxMotors> esc_index{0, 1, 2, 3, 4, 5, 6, 7};
  std::int64_t telemetry_timeout_ns = 100'000'000;  ///< an ESC silent this long is a fault
  std::int64_t reopen_interval_ns = 100'000'000;    ///< re-open attempts while down
  std::int64_t link_check_interval_ns = 20'000'000; ///< IFF_UP/IFF_RUNNING check while up
  std::int64_t confirm_timeout_ns = 50'000'000;     ///< an unconfirmed frame frees its place after this
  std::size_t max_in_flight = 2;  ///< frames in the kernel awaiting their echo (ArduPilot: 2, spec sec. C)
};

/// Consumed CAN IDs as (id, mask) pairs on the 29-bit identifier, for kernel filters.
struct CanIdFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

struct EscBusStats {
  // send() side (RT thread)
  std::uint64_t accepted = 0, rejected_queue_full = 0, rejected_stale = 0, rejected_bus_down = 0, rejected_encode = 0;
  // poll() side
  std::uint64_t sent = 0, confirmed = 0, dropped_stale = 0, dropped_partial = 0, dropped_bus_down = 0,
                dropped_queue_full = 0, dropped_superseded = 0, failed_write = 0;
  std::uint64_t write_retries = 0, write_errors = 0, read_errors = 0, confirm_timeouts = 0, confirm_mismatch = 0;
  std::uint64_t rx_frames = 0, rx_rejected = 0, status_received = 0, status_bad = 0, node_status_received = 0;
  std::uint64_t status_unmapped = 0;  ///< Status from an ESC index no motor is mapped to
  std::uint64_t bus_error_events = 0, bus_off_events = 0, error_passive_events = 0, tx_timeout_events = 0;
  std::uint64_t down_events = 0, reopen_ok = 0, reopen_failed = 0;
  std::uint64_t in_queue = 0;  ///< commands still queued or in the SPSC hand-off
};

/// Per-motor fault bits and bus state, as the RT side sees them.
struct EscFaults {
  std::uint32_t silent_motors = 0;  ///< bit m: motor m never reported or silent > telemetry_timeout
  bool bus_down = false;
  bool bus_off = false;
  bool error_passive = false;
  [[nodiscard]] bool any() const { return silent_motors != 0 || bus_down || bus_off; }
};

class DroneCanEscBus final : public EscBus {
 public:
  DroneCanEscBus(CanTransport& t, const DroneCanEscBusConfig& cfg);
  /// Why the configuration cannot drive the motors (start() then refuses), or nullptr.
  [[nodiscard]] const char* config_error() const { return config_error_; }

  // ---- RT side ---------------------------------------------------------------------------------
  [[nodiscard]] EscSendStatus send(const EscCommand& cmd) override;
  [[nodiscard]] EscTelemetry telemetry(std::uint8_t motor) const override;
  /// Faults at `now_ns` (silent ESCs, bus down / off).
  [[nodiscard]] EscFaults faults(std::int64_t now_ns) const;
  /// The oldest of the motors' last Status stamps, 0 while some motor never reported: feed it as
  /// FailsafeMonitor::on_sensor(Sensor::kEsc, stamp) when > 0, so one silent ESC trips kEscSilent.
  [[nodiscard]] std::int64_t oldest_motor_stamp_ns() const;

  // ---- I/O side (one thread) ---------------------------------------------------------------------
  /// Opens the transport (false when down: poll() keeps retrying; false for good on a config error).
  bool start();
  /// One I/O cycle: drains the hand-off, drops stale commands, writes, reads, checks the link.
  void poll();
  [[nodiscard]] EscBusStats stats() const;
  [[nodiscard]] const LatencyHistogram& confirm_latency() const { return latency_; }
  [[nodiscard]] bool up() const { return up_; }
  /// The 29-bit (id, mask) filters of what this bus consumes, own RawCommand echo included.
  [[nodiscard]] std::array<CanIdFilter, 3> filters() const;

 private:
  struct Snapshot {
    std::array<EscTelemetry, cap::kMaxMotors> motor{};
    bool bus_up = false, bus_off = false, error_passive = false;
  };
  struct InFlight {
    CanFrame frame;
    std::uint64_t seq = 0;
    std::int64_t stamp_ns = 0, write_ns = 0;
    bool last = false;
  };

  void go_down(std::int64_t now);
  void drain_handoff(std::int64_t now);
  void write_some(std::int64_t now);
  void read_some(std::int64_t now);
  void on_frame(const CanFrame& f, std::int64_t now);
  void on_confirm(const CanFrame& f, std::int64_t now);
  void publish();

  CanTransport& t_;
  DroneCanEscBusConfig cfg_;
  std::uint32_t raw_command_id_ = 0;
  const char* config_error_ = nullptr;
  std::uint8_t slots_ = 0;  // RawCommand length: the highest slot in use + 1
  static constexpr std::uint8_t kNoMotor = 0xFF;
  std::array<std::uint8_t, dronecan::kRawCommandMaxCmds> motor_of_slot_{};

  // RT -> I/O
  SpscQueue<CanTxEntry, 16> handoff_;
  std::uint64_t next_seq_ = 0;          // RT thread only
  std::atomic<bool> bus_up_{false};
  std::atomic<std::uint64_t> accepted_{0}, rejected_queue_full_{0}, rejected_stale_{0}, rejected_bus_down_{0},
      rejected_encode_{0};

  // I/O thread
  CanTxQueue queue_;
  RingBuffer<InFlight, 8> in_flight_;
  dronecan::Reassembler rx_;
  Snapshot snap_{};
  bool up_ = false;
  std::uint8_t tx_tid_ = 0;  // the RawCommand TID of the next transfer on the bus
  std::int64_t next_reopen_ns_ = 0, next_link_check_ns_ = 0;
  EscBusStats st_{};
  LatencyHistogram latency_;
  std::atomic<std::uint64_t> taken_from_handoff_{0};

  // I/O -> RT
  mutable TripleBuffer<Snapshot> snapshot_;
};

}  // namespace irbl::hal
