#pragma once
// RingBuffer<T, N>: a bounded FIFO with inline storage (single-threaded; see SpscQueue for the
// cross-thread hand-off). push() on a full ring returns kFull; push_overwrite() drops the oldest
// and counts it, so a log ring never blocks and never loses data silently.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "irbl/support/container_status.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl {

template <typename T, std::size_t N>
class RingBuffer {
  static_assert(N > 0, "RingBuffer needs a positive capacity");

 public:
  static constexpr std::size_t capacity() { return N; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == N; }
  /// Elements dropped by push_overwrite() since construction.
  [[nodiscard]] std::uint64_t overwritten() const { return overwritten_; }

  [[nodiscard]] ContainerStatus push(const T& v) {
    if (size_ == N) return ContainerStatus::kFull;
    buf_[(head_ + size_) % N] = v;
    ++size_;
    return ContainerStatus::kOk;
  }

  /// Stores v; when full the oldest element is dropped (and counted) to make room.
  void push_overwrite(const T& v) {
    if (size_ == N) {
      head_ = (head_ + 1) % N;
      --size_;
      ++overwritten_;
    }
    buf_[(head_ + size_) % N] = v;
    ++size_;
  }

  [[nodiscard]] ContainerStatus pop(T& out) {
    if (size_ == 0) return ContainerStatus::kEmpty;
    out = buf_[head_];
    head_ = (head_ + 1) % N;
    --size_;
    return ContainerStatus::kOk;
  }

  /// i = 0 is the oldest element; nullptr past size().
  [[nodiscard]] const T* at(std::size_t i) const { return i < size_ ? &buf_[(head_ + i) % N] : nullptr; }
  [[nodiscard]] T* at(std::size_t i) { return i < size_ ? &buf_[(head_ + i) % N] : nullptr; }
  const T* newest() const { return size_ ? &buf_[(head_ + size_ - 1) % N] : nullptr; }

  void clear() {
    head_ = 0;
    size_ = 0;
  }

 private:
  T buf_[N]{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t overwritten_ = 0;
};

}  // namespace irbl
