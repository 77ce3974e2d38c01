#pragma once
// StaticVector<T, N>: a vector with inline storage for N elements. No heap, ever.
// Inserting past N returns ContainerStatus::kFull and leaves the vector unchanged.
#include <cstddef>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

#include "irbl/support/container_status.hpp"

namespace irbl {

template <typename T, std::size_t N>
class StaticVector {
  static_assert(N > 0, "StaticVector needs a positive capacity");

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  StaticVector() = default;
  StaticVector(const StaticVector& other) { copy_from(other); }
  StaticVector& operator=(const StaticVector& other) {
    if (this != &other) {
      clear();
      copy_from(other);
    }
    return *this;
  }
  StaticVector(StaticVector&& other) noexcept(std::is_nothrow_move_constructible_v<T>) {
    move_from(std::move(other));
  }
  StaticVector& operator=(StaticVector&& other) noexcept(std::is_nothrow_move_constructible_v<T>) {
    if (this != &other) {
      clear();
      move_from(std::move(other));
    }
    return *this;
  }
  ~StaticVector() { clear(); }

  static constexpr std::size_t capacity() { return N; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == N; }

  [[nodiscard]] ContainerStatus push_back(const T& v) { return emplace_back(v); }
  [[nodiscard]] ContainerStatus push_back(T&& v) { return emplace_back(std::move(v)); }

  template <typename... Args>
  [[nodiscard]] ContainerStatus emplace_back(Args&&... args) {
    if (size_ == N) return ContainerStatus::kFull;
    ::new (static_cast<void*>(slot(size_))) T(std::forward<Args>(args)...);
    ++size_;
    return ContainerStatus::kOk;
  }

  [[nodiscard]] ContainerStatus pop_back() {
    if (size_ == 0) return ContainerStatus::kEmpty;
    --size_;
    std::destroy_at(slot(size_));
    return ContainerStatus::kOk;
  }

  /// Removes element i by moving the last one into its place (O(1), order not kept).
  [[nodiscard]] ContainerStatus swap_erase(std::size_t i) {
    if (i >= size_) return ContainerStatus::kOutOfRange;
    if (i != size_ - 1) *slot(i) = std::move(*slot(size_ - 1));
    return pop_back();
  }

  /// Removes element i keeping order (O(n)).
  [[nodiscard]] ContainerStatus erase(std::size_t i) {
    if (i >= size_) return ContainerStatus::kOutOfRange;
    for (std::size_t k = i + 1; k < size_; ++k) *slot(k - 1) = std::move(*slot(k));
    return pop_back();
  }

  /// Shrinks to n elements (n >= size() is a no-op).
  void truncate(std::size_t n) {
    while (size_ > n) {
      --size_;
      std::destroy_at(slot(size_));
    }
  }
  void clear() { truncate(0); }

  /// Checked access: nullptr past size().
  [[nodiscard]] T* at(std::size_t i) { return i < size_ ? slot(i) : nullptr; }
  [[nodiscard]] const T* at(std::size_t i) const { return i < size_ ? slot(i) : nullptr; }

  /// Unchecked access; callers index within [0, size()).
  T& operator[](std::size_t i) { return *slot(i); }
  const T& operator[](std::size_t i) const { return *slot(i); }

  T& back() { return *slot(size_ - 1); }
  const T& back() const { return *slot(size_ - 1); }
  T& front() { return *slot(0); }
  const T& front() const { return *slot(0); }

  T* data() { return slot(0); }
  const T* data() const { return slot(0); }
  iterator begin() { return data(); }
  iterator end() { return data() + size_; }
  const_iterator begin() const { return data(); }
  const_iterator end() const { return data() + size_; }

  std::span<T> span() { return {data(), size_}; }
  std::span<const T> span() const { return {data(), size_}; }

 private:
  T* slot(std::size_t i) { return std::launder(reinterpret_cast<T*>(storage_)) + i; }
  const T* slot(std::size_t i) const { return std::launder(reinterpret_cast<const T*>(storage_)) + i; }

  void copy_from(const StaticVector& other) {
    for (std::size_t i = 0; i < other.size_; ++i) ::new (static_cast<void*>(slot(i))) T(other[i]);
    size_ = other.size_;
  }
  void move_from(StaticVector&& other) {
    for (std::size_t i = 0; i < other.size_; ++i) ::new (static_cast<void*>(slot(i))) T(std::move(other[i]));
    size_ = other.size_;
    other.clear();
  }

  alignas(T) unsigned char storage_[sizeof(T) * N];
  std::size_t size_ = 0;
};

}  // namespace irbl
