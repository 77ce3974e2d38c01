#pragma once
// TripleBuffer<T>: latest-value hand-off between one writer and one reader in different rate
// groups, lock-free and wait-free. The writer fills its private slot and publishes it; the reader
// takes the newest published slot. Neither ever waits for the other and no value is torn.
// (The reader may see the same value twice or skip intermediate ones: it wants the latest.)
#include <atomic>
#include <cstdint>

namespace irbl {

template <typename T>
class TripleBuffer {
  static constexpr std::uint8_t kFresh = 0x4;  // bit set in `middle_` when it holds an unread value
  static constexpr std::uint8_t kIndex = 0x3;

 public:
  /// Writer side: the slot to fill. Valid until publish().
  T& write_slot() { return slots_[back_]; }
  /// Writer side: makes the filled slot the newest value.
  void publish() {
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<std::uint8_t>(old & kIndex);
    ++published_;
  }
  /// Reader side: swaps in the newest value if one was published since the last call; returns
  /// true when `read()` changed.
  bool update() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = static_cast<std::uint8_t>(old & kIndex);
    return true;
  }
  /// Reader side: the value taken by the last update() (value-initialised before any).
  const T& read() const { return slots_[front_]; }
  /// Writer-side count of publishes (for telemetry).
  [[nodiscard]] std::uint64_t published() const { return published_; }

 private:
  T slots_[3]{};
  std::uint8_t back_ = 0;                  // writer's slot
  std::atomic<std::uint8_t> middle_{1};    // shared slot index (+ fresh flag)
  std::uint8_t front_ = 2;                 // reader's slot
  std::uint64_t published_ = 0;
};

}  // namespace irbl
