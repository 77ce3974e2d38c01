#pragma once
// In-process loopback CAN medium for tests: every open FakeCanTransport receives what the others
// write (through its 29-bit filters), and the writer gets its own frame back as a TX confirmation
// (what CAN_RAW_RECV_OWN_MSGS gives on vcan). The test controls the clock, the link state, the
// kernel TX budget (ENOBUFS), write errors and error frames.
#include <cstdint>
#include <deque>
#include <vector>

#include "irbl/hal/linux/can_transport.hpp"
#include "irbl/hal/linux/dronecan_esc_bus.hpp"

namespace irbl::test {

class FakeCanTransport;

struct FakeCanBus {
  std::int64_t now = 1'000'000'000;
  bool link = true;
  int tx_budget = -1;        ///< writes accepted before kWouldBlock (-1: unlimited)
  int fail_next_writes = 0;  ///< next writes fail with kError
  std::vector<FakeCanTransport*> nodes;
  std::vector<hal::CanFrame> wire;  ///< every frame that went on the bus, in order
  void set_link(bool up);
  void inject_errors(const hal::CanBusErrors& e);
};

class FakeCanTransport final : public hal::CanTransport {
 public:
  FakeCanTransport(FakeCanBus& bus, std::vector<hal::CanIdFilter> filters = {}) : bus_(bus), filters_(std::move(filters)) {
    bus_.nodes.push_back(this);
  }
  hal::CanIoStatus open() override {
    ++opens;
    if (!bus_.link) return hal::CanIoStatus::kDown;
    open_ = true;
    pending_down_ = false;
    return hal::CanIoStatus::kOk;
  }
  void close() override {
    open_ = false;
    rx_.clear();
  }
  [[nodiscard]] bool is_open() const override { return open_; }
  [[nodiscard]] bool link_up() override { return bus_.link; }
  hal::CanIoStatus write(const hal::CanFrame& f) override {
    if (!open_ || !bus_.link) return hal::CanIoStatus::kDown;
    if (bus_.fail_next_writes > 0) {
      --bus_.fail_next_writes;
      return hal::CanIoStatus::kError;
    }
    if (bus_.tx_budget == 0) return hal::CanIoStatus::kWouldBlock;
    if (bus_.tx_budget > 0) --bus_.tx_budget;
    bus_.wire.push_back(f);
    for (FakeCanTransport* n : bus_.nodes) {
      if (n == this || !n->open_ || !n->matches(f)) continue;
      hal::CanRxEvent ev;
      ev.frame = f;
      ev.frame.stamp_ns = bus_.now;
      n->rx_.push_back(ev);
    }
    hal::CanRxEvent echo;
    echo.kind = hal::CanRxEvent::Kind::kTxConfirm;
    echo.frame = f;
    if (echo_own) rx_.push_back(echo);
    return hal::CanIoStatus::kOk;
  }
  hal::CanIoStatus read(hal::CanRxEvent& ev) override {
    if (!open_) return hal::CanIoStatus::kDown;
    if (pending_down_) {  // the kernel reports ENETDOWN once through sk_err
      pending_down_ = false;
      return hal::CanIoStatus::kDown;
    }
    if (rx_.empty()) return hal::CanIoStatus::kWouldBlock;
    ev = rx_.front();
    rx_.pop_front();
    return hal::CanIoStatus::kOk;
  }
  [[nodiscard]] std::int64_t now_ns() const override { return bus_.now; }

  bool matches(const hal::CanFrame& f) const {
    if (filters_.empty()) return true;
    for (const auto& fl : filters_)
      if ((f.id & fl.mask) == (fl.id & fl.mask)) return true;
    return false;
  }
  void push_event(const hal::CanRxEvent& ev) { rx_.push_back(ev); }
  void mark_down() { if (open_) pending_down_ = true; }

  bool echo_own = true;
  int opens = 0;

 private:
  FakeCanBus& bus_;
  std::vector<hal::CanIdFilter> filters_;
  std::deque<hal::CanRxEvent> rx_;
  bool open_ = false;
  bool pending_down_ = false;
};

inline void FakeCanBus::set_link(bool up) {
  link = up;
  if (!up)
    for (FakeCanTransport* n : nodes) n->mark_down();
}
inline void FakeCanBus::inject_errors(const hal::CanBusErrors& e) {
  for (FakeCanTransport* n : nodes) {
    hal::CanRxEvent ev;
    ev.kind = hal::CanRxEvent::Kind::kBusError;
    ev.errors = e;
    if (n->is_open()) n->push_event(ev);
  }
}

}  // namespace irbl::test
