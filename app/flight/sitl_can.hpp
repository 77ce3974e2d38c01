#pragma once
// The SITL's ESC bus on the robot's CAN code: the flight side is hal::DroneCanEscBus (hal/linux/can)
// over SitlCanTransport, an in-process CanTransport; on the far side SitlEscNodes, simulated
// DroneCAN ESCs, decode each RawCommand with the project's codec, drive the quadrotor's motors and
// answer with one esc.Status per motor (ESC i is node kEscNodeBase + i and reports esc_index i;
// rpm, current, voltage and temperature from the motor model of app/models), as irbl-esc-sim does
// on a real interface. ESCs hold their last command (no command timeout, as irbl-esc-sim).
//
// Transport faults, as SocketCanTransport reports them on a real controller:
//  - bus-off: an error frame (bus_off), then every write fails with ENOBUFS (the stopped TX
//    queue) and nothing is received, until the restart, reported by an error frame (restarted);
//  - ENOBUFS: a fraction of the writes fail with the kernel-queue-full status (kWouldBlock).
//
// Threads: write()/read() are the flight side's (the attitude group runs the bus's I/O inline);
// SitlEscNodes::tick() is the physics tick's. They meet in two SPSC queues; the fault setters and
// the counters are atomics. Nothing allocates after construction.
#include <array>
#include <atomic>
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/dronecan/reassembler.hpp"
#include "irbl/hal/clock.hpp"
#include "irbl/hal/linux/can_transport.hpp"
#include "irbl/models/esc_motor_model.hpp"
#include "irbl/models/sim_rng.hpp"
#include "irbl/support/ring_buffer.hpp"
#include "irbl/support/spsc_queue.hpp"

namespace irbl::app {

/// What the transport did (flight side), read after the run or from the flight thread.
struct SitlCanCounters {
  std::uint64_t frames_out = 0;       ///< our frames put on the bus
  std::uint64_t frames_in = 0;        ///< ESC frames we received
  std::uint64_t enobufs = 0;          ///< writes the ENOBUFS fault refused
  std::uint64_t writes_bus_off = 0;   ///< writes refused while bus-off
  std::uint64_t missed_bus_off = 0;   ///< ESC frames our controller missed while bus-off
  std::uint64_t queue_full = 0;       ///< frames lost to a full in-process queue (none expected)
  std::uint64_t bus_off_events = 0;   ///< bus-off error frames reported
  std::uint64_t restarts = 0;         ///< restart error frames reported
};

class SitlCanTransport final : public hal::CanTransport {
 public:
  SitlCanTransport(const hal::Clock& clock, std::uint64_t seed) : clock_(clock), rng_(seed ^ 0x5ca1ab1eULL) {}

  hal::CanIoStatus open() override {
    open_ = true;
    return hal::CanIoStatus::kOk;
  }
  void close() override {
    open_ = false;
    echoes_.clear();
  }
  [[nodiscard]] bool is_open() const override { return open_; }
  /// IFF_UP stays set through a bus-off (SocketCanTransport::link_up reads IFF_UP).
  [[nodiscard]] bool link_up() override { return true; }
  hal::CanIoStatus write(const hal::CanFrame& f) override;
  hal::CanIoStatus read(hal::CanRxEvent& ev) override;
  [[nodiscard]] std::int64_t now_ns() const override { return clock_.now_ns(); }

  // Faults (any thread).
  void set_bus_off(bool on) { bus_off_.store(on); }
  void set_enobufs(double rate) { enobufs_rate_.store(rate); }

  [[nodiscard]] SitlCanCounters counters() const;

 private:
  friend class SitlEscNodes;
  static constexpr std::size_t kToEscs = 64, kFromEscs = 256;

  const hal::Clock& clock_;
  models::SimRng rng_;  // flight side only
  bool open_ = false;
  bool reported_off_ = false;  // flight side: the bus-off error frame was read, the restart not yet
  RingBuffer<hal::CanFrame, 8> echoes_;  // our own frames back (CAN_RAW_RECV_OWN_MSGS)
  SpscQueue<hal::CanFrame, kToEscs> to_escs_;
  SpscQueue<hal::CanFrame, kFromEscs> from_escs_;
  std::atomic<bool> bus_off_{false};
  std::atomic<double> enobufs_rate_{0.0};
  std::atomic<std::uint64_t> frames_out_{0}, frames_in_{0}, enobufs_{0}, writes_bus_off_{0}, missed_bus_off_{0},
      queue_full_{0}, bus_off_events_{0}, restarts_{0};
};

/// What the ESC nodes did.
struct SitlEscCounters {
  std::uint64_t commands = 0;     ///< RawCommands decoded
  std::uint64_t rx_rejected = 0;  ///< frames that did not make a RawCommand
  std::uint64_t status_sent = 0;  ///< esc.Status transfers answered
};

class SitlEscNodes {
 public:
  static constexpr std::uint8_t kEscNodeBase = 20;  ///< irbl-esc-sim's default --node-base
  /// `motors` ESCs (at most cap::kMaxMotors), each starting at normalised command `initial`.
  SitlEscNodes(SitlCanTransport& bus, std::size_t motors, double initial, const models::EscMotorParams& params);

  /// One physics tick of dt seconds: each RawCommand that arrived sets the motors' commands (the
  /// newest wins) and is answered with Status; the motor models advance. `command` (one entry per
  /// motor) holds the normalised command each motor follows.
  void tick(double dt, std::span<double> command);
  /// One ESC stops reporting (its motor still follows the commands).
  void set_reporting(std::size_t motor, bool on) {
    if (motor < cap::kMaxMotors) silent_[motor].store(!on);
  }
  [[nodiscard]] SitlEscCounters counters() const {
    return {commands_.load(), rx_rejected_.load(), status_sent_.load()};
  }

 private:
  void answer(std::size_t motor);

  SitlCanTransport& bus_;
  std::size_t motors_;
  models::EscMotorParams params_;
  dronecan::Reassembler rx_;
  std::array<std::int16_t, cap::kMaxMotors> raw_{};
  std::array<models::EscMotorState, cap::kMaxMotors> state_{};
  std::array<std::uint8_t, cap::kMaxMotors> tid_{};
  std::array<std::atomic<bool>, cap::kMaxMotors> silent_{};
  std::atomic<std::uint64_t> commands_{0}, rx_rejected_{0}, status_sent_{0};
};

}  // namespace irbl::app
