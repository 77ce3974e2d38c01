#pragma once
// InitArena: a bump allocator over one caller-provided block, for allocation during init only
// (the F Prime pattern: every buffer is placed before the first RT cycle). After seal(), every
// request fails with kSealed and is counted, so an accidental run-time allocation is visible.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <type_traits>

namespace irbl {

enum class ArenaStatus : std::uint8_t { kOk = 0, kExhausted, kSealed, kBadAlignment };

class InitArena {
 public:
  explicit InitArena(std::span<std::byte> block) : block_(block) {}
  InitArena(const InitArena&) = delete;
  InitArena& operator=(const InitArena&) = delete;

  /// Raw bytes, aligned to `align` (a power of two). nullptr with last_status() set on failure.
  [[nodiscard]] void* allocate_bytes(std::size_t bytes, std::size_t align) {
    if (sealed_) return fail(ArenaStatus::kSealed);
    if (align == 0 || (align & (align - 1)) != 0) return fail(ArenaStatus::kBadAlignment);
    void* p = block_.data() + used_;
    std::size_t space = block_.size() - used_;
    if (std::align(align, bytes, p, space) == nullptr) return fail(ArenaStatus::kExhausted);
    used_ = static_cast<std::size_t>(static_cast<std::byte*>(p) - block_.data()) + bytes;
    last_ = ArenaStatus::kOk;
    return p;
  }

  /// `count` value-initialised objects of T. T must be trivially destructible: the arena never
  /// runs destructors (its objects live for the whole flight).
  template <typename T>
  [[nodiscard]] T* allocate(std::size_t count = 1) {
    static_assert(std::is_trivially_destructible_v<T>, "InitArena objects are never destroyed");
    if (count > (block_.size() / sizeof(T)) + 1) {
      fail(ArenaStatus::kExhausted);
      return nullptr;
    }
    void* p = allocate_bytes(sizeof(T) * count, alignof(T));
    if (p == nullptr) return nullptr;
    T* first = static_cast<T*>(p);
    for (std::size_t i = 0; i < count; ++i) ::new (static_cast<void*>(first + i)) T();
    return first;
  }

  /// Ends init: every later request fails with kSealed.
  void seal() { sealed_ = true; }
  [[nodiscard]] bool sealed() const { return sealed_; }
  [[nodiscard]] std::size_t used() const { return used_; }
  [[nodiscard]] std::size_t capacity() const { return block_.size(); }
  [[nodiscard]] ArenaStatus last_status() const { return last_; }
  /// Requests refused since construction (exhausted, sealed or bad alignment).
  [[nodiscard]] std::uint64_t failures() const { return failures_; }

 private:
  void* fail(ArenaStatus s) {
    last_ = s;
    ++failures_;
    return nullptr;
  }

  std::span<std::byte> block_;
  std::size_t used_ = 0;
  bool sealed_ = false;
  ArenaStatus last_ = ArenaStatus::kOk;
  std::uint64_t failures_ = 0;
};

}  // namespace irbl
