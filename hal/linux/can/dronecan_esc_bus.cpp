#include "irbl/hal/linux/dronecan_esc_bus.hpp"

#include <algorithm>

#include "irbl/dronecan/can_id.hpp"
#include "irbl/dronecan/tail_byte.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"

namespace irbl::hal {

namespace dc = irbl::dronecan;

DroneCanEscBus::DroneCanEscBus(CanTransport& t, const DroneCanEscBusConfig& cfg)
    : t_(t), cfg_(cfg), rx_(dc::ReassemblerConfig{}) {
  motor_of_slot_.fill(kNoMotor);
  if (cfg_.motor_count > cap::kMaxMotors) config_error_ = "motor_count exceeds kMaxMotors";
  for (std::size_t m = 0; m < cfg_.motor_count && config_error_ == nullptr; ++m) {
    const std::uint8_t slot = cfg_.esc_index[m];
    if (slot >= dc::kRawCommandMaxCmds) {
      config_error_ = "esc_index entry beyond RawCommand's 20 slots";
    } else if (motor_of_slot_[slot] != kNoMotor) {
      config_error_ = "esc_index names one ESC for two motors";
    } else {
      motor_of_slot_[slot] = static_cast<std::uint8_t>(m);
      slots_ = std::max<std::uint8_t>(slots_, static_cast<std::uint8_t>(slot + 1));
    }
  }
  if (config_error_ != nullptr) cfg_.motor_count = 0;  // send() then commands nothing
  if (cfg_.max_in_flight < 1) cfg_.max_in_flight = 1;
  if (cfg_.max_in_flight > in_flight_.capacity()) cfg_.max_in_flight = in_flight_.capacity();
  (void)dc::encode_can_id(dc::CanId{cfg_.priority, dc::TransferKind::kMessage, dc::kRawCommandId, cfg_.node_id, 0, 0},
                          raw_command_id_);
  (void)rx_.accept_type({dc::TransferKind::kMessage, dc::kEscStatusId, dc::kEscStatusSignature, dc::kEscStatusSize});
  (void)rx_.accept_type({dc::TransferKind::kMessage, dc::kNodeStatusId, dc::kNodeStatusSignature, dc::kNodeStatusSize});
}

std::array<CanIdFilter, 3> DroneCanEscBus::filters() const {
  // Message IDs: bits 23-8 type ID, bit 7 service flag (sec. B3). Any source for Status/NodeStatus;
  // our own RawCommand exactly (its echo is the TX confirmation).
  constexpr std::uint32_t kTypeMask = (0xFFFFU << 8) | 0x80U;
  return {CanIdFilter{static_cast<std::uint32_t>(dc::kEscStatusId) << 8, kTypeMask},
          CanIdFilter{static_cast<std::uint32_t>(dc::kNodeStatusId) << 8, kTypeMask},
          CanIdFilter{raw_command_id_, CanFrame::kMaxExtendedId}};
}

// ---- RT side -------------------------------------------------------------------------------------
EscSendStatus DroneCanEscBus::send(const EscCommand& cmd) {
  if (!bus_up_.load(std::memory_order_acquire)) {
    rejected_bus_down_.fetch_add(1, std::memory_order_relaxed);
    return EscSendStatus::kBusDown;
  }
  if (cmd.deadline_ns <= cmd.stamp_ns) {
    rejected_stale_.fetch_add(1, std::memory_order_relaxed);
    return EscSendStatus::kStale;
  }
  // Every slot up to the highest in use; a slot no motor drives, or one the command leaves out,
  // gets 0: zero throttle.
  dc::RawCommand rc;
  rc.count = slots_;
  const std::size_t n = cmd.motor_count < cfg_.motor_count ? cmd.motor_count : cfg_.motor_count;
  for (std::size_t i = 0; i < n; ++i) rc.cmd[cfg_.esc_index[i]] = dc::throttle_to_raw(cmd.throttle[i]);
  std::array<std::uint8_t, dc::kRawCommandMaxSize> payload{};
  std::size_t size = 0;
  CanTxEntry e;
  std::size_t frames = 0;
  if (dc::encode_raw_command(rc, payload, size) != dc::CodecError::kOk ||
      dc::encode_transfer({dc::CanId{cfg_.priority, dc::TransferKind::kMessage, dc::kRawCommandId, cfg_.node_id, 0, 0},
                           0, dc::kRawCommandSignature},  // the TID is set when it goes out (write_some)
                          std::span<const std::uint8_t>(payload.data(), size), e.frames, frames) != dc::EncodeError::kOk) {
    rejected_encode_.fetch_add(1, std::memory_order_relaxed);
    return EscSendStatus::kQueueFull;
  }
  e.count = static_cast<std::uint8_t>(frames);
  e.seq = next_seq_;
  e.stamp_ns = cmd.stamp_ns;
  e.deadline_ns = cmd.deadline_ns;
  if (handoff_.try_push(e) != ContainerStatus::kOk) {
    rejected_queue_full_.fetch_add(1, std::memory_order_relaxed);
    return EscSendStatus::kQueueFull;
  }
  ++next_seq_;
  accepted_.fetch_add(1, std::memory_order_relaxed);
  return EscSendStatus::kQueued;
}

EscTelemetry DroneCanEscBus::telemetry(std::uint8_t motor) const {
  snapshot_.update();
  return motor < cap::kMaxMotors ? snapshot_.read().motor[motor] : EscTelemetry{};
}

EscFaults DroneCanEscBus::faults(std::int64_t now_ns) const {
  snapshot_.update();
  const Snapshot& s = snapshot_.read();
  EscFaults f;
  for (std::size_t m = 0; m < cfg_.motor_count; ++m) {
    const std::int64_t st = s.motor[m].stamp_ns;
    if (st == 0 || now_ns - st > cfg_.telemetry_timeout_ns) f.silent_motors |= 1U << m;
  }
  f.bus_down = !s.bus_up;
  f.bus_off = s.bus_off;
  f.error_passive = s.error_passive;
  return f;
}

std::int64_t DroneCanEscBus::oldest_motor_stamp_ns() const {
  snapshot_.update();
  const Snapshot& s = snapshot_.read();
  std::int64_t oldest = 0;
  for (std::size_t m = 0; m < cfg_.motor_count; ++m) {
    const std::int64_t st = s.motor[m].stamp_ns;
    if (st == 0) return 0;
    if (oldest == 0 || st < oldest) oldest = st;
  }
  return oldest;
}

// ---- I/O side ------------------------------------------------------------------------------------
bool DroneCanEscBus::start() {
  if (config_error_ != nullptr) return false;
  const std::int64_t now = t_.now_ns();
  if (t_.link_up() && t_.open() == CanIoStatus::kOk) {
    up_ = true;
    next_link_check_ns_ = now + cfg_.link_check_interval_ns;
  } else {
    t_.close();
    up_ = false;
    next_reopen_ns_ = now + cfg_.reopen_interval_ns;
  }
  bus_up_.store(up_, std::memory_order_release);
  publish();
  return up_;
}

void DroneCanEscBus::go_down(std::int64_t now) {
  up_ = false;
  bus_up_.store(false, std::memory_order_release);
  t_.close();
  queue_.clear([&](const CanTxEntry& e) {
    if (e.next == 0) ++st_.dropped_bus_down; else ++st_.dropped_partial;
  });
  in_flight_.clear();
  ++st_.down_events;
  next_reopen_ns_ = now + cfg_.reopen_interval_ns;
}

void DroneCanEscBus::drain_handoff(std::int64_t /*now*/) {
  CanTxEntry e;
  while (handoff_.try_pop(e) == ContainerStatus::kOk) {
    taken_from_handoff_.fetch_add(1, std::memory_order_relaxed);
    if (!up_) {
      ++st_.dropped_bus_down;
      continue;
    }
    // The newest RawCommand supersedes a queued one none of whose frames went out yet (one the
    // kernel refused with ENOBUFS, or one of a burst): the ESCs would only be given it to be
    // overwritten, a cycle late.
    queue_.drop_if([&](const CanTxEntry& q) { return q.next == 0 && q.frames[0].id == e.frames[0].id; },
                   [&](const CanTxEntry&) { ++st_.dropped_superseded; });
    if (!queue_.push(e)) ++st_.dropped_queue_full;
  }
}

void DroneCanEscBus::write_some(std::int64_t now) {
  // Stale commands leave the queue unsent: a late motor command is worse than none.
  queue_.drop_expired(now, [&](const CanTxEntry& e) {
    if (e.next == 0) ++st_.dropped_stale; else ++st_.dropped_partial;
  });
  if (!in_flight_.empty() && now - in_flight_.at(0)->write_ns > cfg_.confirm_timeout_ns) {
    ++st_.confirm_timeouts;  // echoes lost (driver without echo, or flushed): free the places
    in_flight_.clear();
  }
  while (in_flight_.size() < cfg_.max_in_flight) {
    CanTxEntry* e = queue_.front();
    if (e == nullptr) return;
    // One TID per transfer on the bus (B3): given when the first frame goes out, so commands that
    // never did (stale, superseded, refused) leave no gap a receiver could read as a stale TID.
    if (e->next == 0) {
      for (std::uint8_t i = 0; i < e->count; ++i) {
        CanFrame& fr = e->frames[i];
        if (fr.len > 0) fr.data[fr.len - 1] = static_cast<std::uint8_t>((fr.data[fr.len - 1] & 0xE0U) | tx_tid_);
      }
    }
    const CanFrame& f = e->frames[e->next];
    const CanIoStatus s = t_.write(f);
    if (s == CanIoStatus::kWouldBlock) {  // EAGAIN/ENOBUFS: kernel queue full, retry next cycle (or superseded)
      ++st_.write_retries;
      return;
    }
    if (s == CanIoStatus::kDown) {
      go_down(now);
      return;
    }
    if (s == CanIoStatus::kError) {
      ++st_.write_errors;
      ++st_.failed_write;
      queue_.remove(e);
      continue;
    }
    const bool last = e->next + 1U == e->count;
    if (e->next == 0) tx_tid_ = dc::next_transfer_id(tx_tid_);
    (void)in_flight_.push(InFlight{f, e->seq, e->stamp_ns, now, last});
    ++e->next;
    if (last) {
      ++st_.sent;
      queue_.remove(e);
    }
  }
}

void DroneCanEscBus::on_confirm(const CanFrame& f, std::int64_t now) {
  InFlight head;
  if (in_flight_.pop(head) != ContainerStatus::kOk) {
    ++st_.confirm_mismatch;  // an echo we no longer wait for (after a confirm timeout)
    return;
  }
  if (!head.frame.same_frame(f)) ++st_.confirm_mismatch;
  if (head.last) {
    ++st_.confirmed;
    latency_.add(now - head.stamp_ns);
  }
}

void DroneCanEscBus::on_frame(const CanFrame& f, std::int64_t now) {
  ++st_.rx_frames;
  const dc::RxResult r = rx_.accept(f, now);
  if (r == dc::RxResult::kInProgress) return;
  if (r != dc::RxResult::kComplete) {
    ++st_.rx_rejected;
    return;
  }
  const dc::RxTransfer& tr = rx_.transfer();
  if (tr.id.data_type_id == dc::kEscStatusId) {
    dc::EscStatus s;
    if (dc::decode_esc_status(tr.payload, s) != dc::CodecError::kOk) {
      ++st_.status_bad;
      return;
    }
    const std::uint8_t motor = s.esc_index < motor_of_slot_.size() ? motor_of_slot_[s.esc_index] : kNoMotor;
    if (motor == kNoMotor) {
      ++st_.status_unmapped;
      return;
    }
    EscTelemetry& m = snap_.motor[motor];
    m.stamp_ns = now;
    m.rpm = static_cast<float>(s.rpm);
    m.voltage = s.voltage;
    m.current = s.current;
    m.temperature_c = s.temperature - 273.15F;  // Status carries kelvin (B1/B2)
    m.error_count = s.error_count;
    ++st_.status_received;
  } else if (tr.id.data_type_id == dc::kNodeStatusId) {
    ++st_.node_status_received;
  }
}

void DroneCanEscBus::read_some(std::int64_t now) {
  for (int i = 0; i < 256; ++i) {  // bounded per cycle
    CanRxEvent ev;
    const CanIoStatus s = t_.read(ev);
    if (s == CanIoStatus::kWouldBlock) return;
    if (s == CanIoStatus::kDown) {
      go_down(now);
      return;
    }
    if (s == CanIoStatus::kError) {
      ++st_.read_errors;
      return;
    }
    switch (ev.kind) {
      case CanRxEvent::Kind::kFrame: on_frame(ev.frame, now); break;
      case CanRxEvent::Kind::kTxConfirm:
        on_confirm(ev.frame, now);
        snap_.bus_off = false;  // a frame got out: the controller is back on the bus
        break;
      case CanRxEvent::Kind::kBusError:
        ++st_.bus_error_events;
        if (ev.errors.bus_off) { ++st_.bus_off_events; snap_.bus_off = true; }
        if (ev.errors.error_passive) { ++st_.error_passive_events; snap_.error_passive = true; }
        if (ev.errors.tx_timeout) ++st_.tx_timeout_events;
        if (ev.errors.restarted) { snap_.bus_off = false; snap_.error_passive = false; }
        break;
    }
  }
}

void DroneCanEscBus::publish() {
  snap_.bus_up = up_;
  snapshot_.write_slot() = snap_;
  snapshot_.publish();
}

void DroneCanEscBus::poll() {
  const std::int64_t now = t_.now_ns();
  if (!up_) {
    drain_handoff(now);
    if (now >= next_reopen_ns_ && config_error_ == nullptr) {  // a bad map never reaches the bus
      next_reopen_ns_ = now + cfg_.reopen_interval_ns;
      if (t_.link_up() && t_.open() == CanIoStatus::kOk) {
        up_ = true;
        in_flight_.clear();
        snap_.bus_off = false;
        next_link_check_ns_ = now + cfg_.link_check_interval_ns;
        bus_up_.store(true, std::memory_order_release);
        ++st_.reopen_ok;
      } else {
        t_.close();
        ++st_.reopen_failed;
      }
    }
    publish();
    return;
  }
  if (now >= next_link_check_ns_) {
    next_link_check_ns_ = now + cfg_.link_check_interval_ns;
    if (!t_.link_up()) {
      go_down(now);
      publish();
      return;
    }
  }
  drain_handoff(now);
  read_some(now);  // confirmations first: they free in-flight places
  if (up_) write_some(now);
  if (up_) read_some(now);
  publish();
}

EscBusStats DroneCanEscBus::stats() const {
  EscBusStats s = st_;
  s.accepted = accepted_.load(std::memory_order_relaxed);
  s.rejected_queue_full = rejected_queue_full_.load(std::memory_order_relaxed);
  s.rejected_stale = rejected_stale_.load(std::memory_order_relaxed);
  s.rejected_bus_down = rejected_bus_down_.load(std::memory_order_relaxed);
  s.rejected_encode = rejected_encode_.load(std::memory_order_relaxed);
  s.rx_rejected = st_.rx_rejected;
  s.in_queue = (s.accepted - taken_from_handoff_.load(std::memory_order_relaxed)) + queue_.size();
  return s;
}

}  // namespace irbl::hal
