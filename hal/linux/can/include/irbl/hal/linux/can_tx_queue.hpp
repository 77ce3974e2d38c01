#pragma once
// Fixed-capacity priority TX queue of transfers (1..N frames each), with a deadline per entry.
// Order: lowest CAN ID first (the bus's own arbitration order), FIFO among equal IDs: frames with
// the same CAN ID must leave in queue order (spec lidar-and-can-protocols.md sec. B3, "Driver
// requirement"). Linear scans over at most kCapacity entries: no heap, bounded time.
#include <array>
#include <cstddef>
#include <cstdint>

#include "irbl/dronecan/transfer_encoder.hpp"
#include "irbl/hal/can_frame.hpp"

namespace irbl::hal {

struct CanTxEntry {
  std::array<CanFrame, 3> frames{};  ///< a RawCommand for up to 8 motors is 14 bytes = 3 frames
  std::uint8_t count = 0;
  std::uint8_t next = 0;             ///< frames already written
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;         ///< when the RT group produced it
  std::int64_t deadline_ns = 0;      ///< not written after this
};

class CanTxQueue {
 public:
  static constexpr std::size_t kCapacity = 16;

  bool push(const CanTxEntry& e) {
    if (size_ == kCapacity) return false;
    for (auto& s : slots_) {
      if (!s.used) {
        s.used = true;
        s.e = e;
        ++size_;
        return true;
      }
    }
    return false;
  }
  /// The entry to write next, or nullptr.
  CanTxEntry* front() {
    Slot* best = nullptr;
    for (auto& s : slots_) {
      if (!s.used) continue;
      if (best == nullptr || s.e.frames[0].id < best->e.frames[0].id ||
          (s.e.frames[0].id == best->e.frames[0].id && s.e.seq < best->e.seq))
        best = &s;
    }
    return best == nullptr ? nullptr : &best->e;
  }
  void remove(const CanTxEntry* e) {
    for (auto& s : slots_) {
      if (s.used && &s.e == e) {
        s.used = false;
        --size_;
        return;
      }
    }
  }
  /// Removes entries whose deadline has passed; `on_drop(entry)` is called for each.
  template <typename F>
  void drop_expired(std::int64_t now_ns, F&& on_drop) {
    for (auto& s : slots_) {
      if (s.used && s.e.deadline_ns < now_ns) {
        on_drop(s.e);
        s.used = false;
        --size_;
      }
    }
  }
  /// Removes the entries `pred(entry)` selects; `on_drop(entry)` is called for each.
  template <typename P, typename F>
  void drop_if(P&& pred, F&& on_drop) {
    for (auto& s : slots_) {
      if (s.used && pred(s.e)) {
        on_drop(s.e);
        s.used = false;
        --size_;
      }
    }
  }
  template <typename F>
  void clear(F&& on_drop) {
    for (auto& s : slots_) {
      if (s.used) on_drop(s.e);
      s.used = false;
    }
    size_ = 0;
  }
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  struct Slot {
    bool used = false;
    CanTxEntry e;
  };
  std::array<Slot, kCapacity> slots_{};
  std::size_t size_ = 0;
};

}  // namespace irbl::hal
