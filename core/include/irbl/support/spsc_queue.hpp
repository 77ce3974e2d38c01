#pragma once
// SpscQueue<T, N>: wait-free single-producer / single-consumer queue for the HAL-to-RT hand-off.
// One thread calls try_push, one other thread calls try_pop; neither ever blocks or allocates.
// Free-running 64-bit indices let all N slots hold data (no wasted sentinel slot); N must be a
// power of two so an index maps to a slot by masking.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>

#include "irbl/support/container_status.hpp"

namespace irbl {

template <typename T, std::size_t N>
class SpscQueue {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "SpscQueue capacity must be a power of two");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "SPSC indices must be lock-free");
  static constexpr std::size_t kLine = 64;  // keep producer and consumer indices on separate lines

 public:
  static constexpr std::size_t capacity() { return N; }

  /// Producer side. kFull when the consumer has not caught up (the item is not stored).
  [[nodiscard]] ContainerStatus try_push(const T& v) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ == N) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ == N) return ContainerStatus::kFull;
    }
    buf_[tail & (N - 1)] = v;
    tail_.store(tail + 1, std::memory_order_release);
    return ContainerStatus::kOk;
  }

  /// Consumer side. kEmpty when nothing is queued.
  [[nodiscard]] ContainerStatus try_pop(T& out) {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return ContainerStatus::kEmpty;
    }
    out = buf_[head & (N - 1)];
    head_.store(head + 1, std::memory_order_release);
    return ContainerStatus::kOk;
  }

  /// Approximate (racy by nature); for telemetry only.
  [[nodiscard]] std::size_t size_approx() const {
    return static_cast<std::size_t>(tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire));
  }

 private:
  alignas(kLine) std::atomic<std::uint64_t> head_{0};  // written by consumer
  alignas(kLine) std::uint64_t tail_cache_ = 0;         // consumer's view of tail
  alignas(kLine) std::atomic<std::uint64_t> tail_{0};  // written by producer
  alignas(kLine) std::uint64_t head_cache_ = 0;         // producer's view of head
  alignas(kLine) T buf_[N]{};
};

}  // namespace irbl
