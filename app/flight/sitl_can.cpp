#include "sitl_can.hpp"

#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"
#include "irbl/models/esc_status_report.hpp"

namespace irbl::app {

namespace dc = irbl::dronecan;

hal::CanIoStatus SitlCanTransport::write(const hal::CanFrame& f) {
  if (!open_) return hal::CanIoStatus::kDown;
  if (bus_off_.load()) {  // the controller's TX queue is stopped: the socket queue fills, ENOBUFS
    writes_bus_off_.fetch_add(1);
    return hal::CanIoStatus::kWouldBlock;
  }
  const double rate = enobufs_rate_.load();
  if (rate > 0.0 && rng_.uniform() < rate) {
    enobufs_.fetch_add(1);
    return hal::CanIoStatus::kWouldBlock;
  }
  if (echoes_.full() || to_escs_.try_push(f) != ContainerStatus::kOk) {
    queue_full_.fetch_add(1);
    return hal::CanIoStatus::kWouldBlock;
  }
  (void)echoes_.push(f);
  frames_out_.fetch_add(1);
  return hal::CanIoStatus::kOk;
}

hal::CanIoStatus SitlCanTransport::read(hal::CanRxEvent& ev) {
  if (!open_) return hal::CanIoStatus::kDown;
  const bool off = bus_off_.load();
  if (off != reported_off_) {  // the controller's state change, as an error frame
    reported_off_ = off;
    ev = hal::CanRxEvent{};
    ev.kind = hal::CanRxEvent::Kind::kBusError;
    ev.errors.bus_off = off;
    ev.errors.restarted = !off;
    (off ? bus_off_events_ : restarts_).fetch_add(1);
    return hal::CanIoStatus::kOk;
  }
  if (echoes_.pop(ev.frame) == ContainerStatus::kOk) {
    ev.kind = hal::CanRxEvent::Kind::kTxConfirm;
    return hal::CanIoStatus::kOk;
  }
  hal::CanFrame f;
  while (from_escs_.try_pop(f) == ContainerStatus::kOk) {
    if (off) {  // a bus-off controller receives nothing
      missed_bus_off_.fetch_add(1);
      continue;
    }
    ev.kind = hal::CanRxEvent::Kind::kFrame;
    ev.frame = f;
    ev.frame.stamp_ns = clock_.now_ns();
    frames_in_.fetch_add(1);
    return hal::CanIoStatus::kOk;
  }
  return hal::CanIoStatus::kWouldBlock;
}

SitlCanCounters SitlCanTransport::counters() const {
  return {frames_out_.load(),  frames_in_.load(),  enobufs_.load(),        writes_bus_off_.load(),
          missed_bus_off_.load(), queue_full_.load(), bus_off_events_.load(), restarts_.load()};
}

SitlEscNodes::SitlEscNodes(SitlCanTransport& bus, std::size_t motors, double initial,
                           const models::EscMotorParams& params)
    : bus_(bus), motors_(motors < cap::kMaxMotors ? motors : cap::kMaxMotors), params_(params) {
  (void)rx_.accept_type({dc::TransferKind::kMessage, dc::kRawCommandId, dc::kRawCommandSignature,
                         dc::kRawCommandMaxSize});
  raw_.fill(dc::throttle_to_raw(static_cast<float>(initial)));
  for (std::size_t m = 0; m < motors_; ++m) {
    state_[m].rpm = initial * params_.max_rpm;
    state_[m].voltage = params_.battery_v;
    state_[m].temperature_k = params_.ambient_k;
  }
}

void SitlEscNodes::answer(std::size_t m) {
  const dc::EscStatus st = models::esc_status_report(params_, state_[m], static_cast<std::uint8_t>(m));
  std::array<std::uint8_t, dc::kEscStatusSize> p{};
  std::size_t size = 0;
  std::array<hal::CanFrame, 3> frames{};
  std::size_t n = 0;
  if (dc::encode_esc_status(st, p, size) != dc::CodecError::kOk ||
      dc::encode_transfer({dc::CanId{16, dc::TransferKind::kMessage, dc::kEscStatusId,
                                     static_cast<std::uint8_t>(kEscNodeBase + m), 0, 0},
                           tid_[m], dc::kEscStatusSignature},
                          std::span<const std::uint8_t>(p.data(), size), frames, n) != dc::EncodeError::kOk) {
    return;
  }
  tid_[m] = static_cast<std::uint8_t>((tid_[m] + 1U) & 31U);
  for (std::size_t k = 0; k < n; ++k) {
    if (bus_.from_escs_.try_push(frames[k]) != ContainerStatus::kOk) bus_.queue_full_.fetch_add(1);
  }
  status_sent_.fetch_add(1);
}

void SitlEscNodes::tick(double dt, std::span<double> command) {
  const std::int64_t now = bus_.clock_.now_ns();
  hal::CanFrame f;
  while (bus_.to_escs_.try_pop(f) == ContainerStatus::kOk) {
    const dc::RxResult r = rx_.accept(f, now);
    if (r == dc::RxResult::kInProgress) continue;
    dc::RawCommand rc;
    if (r != dc::RxResult::kComplete || dc::decode_raw_command(rx_.transfer().payload, rc) != dc::CodecError::kOk) {
      rx_rejected_.fetch_add(1);
      continue;
    }
    commands_.fetch_add(1);
    // ESC i takes slot i; a slot the command leaves out is zero throttle (DroneCAN RawCommand).
    for (std::size_t m = 0; m < motors_; ++m) raw_[m] = m < rc.count ? rc.cmd[m] : std::int16_t{0};
    for (std::size_t m = 0; m < motors_; ++m) {
      if (!silent_[m].load()) answer(m);
    }
  }
  for (std::size_t m = 0; m < motors_ && m < command.size(); ++m) {
    models::step_motor(params_, raw_[m], dt, state_[m]);
    command[m] = raw_[m] <= 0 ? 0.0 : static_cast<double>(raw_[m]) / static_cast<double>(dc::kRawCommandMax);
  }
}

}  // namespace irbl::app
