#pragma once
// Allocation guard for tests: the test binary replaces the global operator new/delete (see
// alloc_guard.cpp) and counts every heap allocation made by the current thread while at least one
// AllocGuard is alive on it. Wrap any region that must not allocate:
//
//   irbl::test::AllocGuard guard;
//   for (int i = 0; i < 10000; ++i) pipeline.step(...);
//   EXPECT_EQ(guard.allocations(), 0u);
//
// or use IRBL_EXPECT_NO_HEAP_ALLOC(statement).
#include <gtest/gtest.h>

#include <cstdint>

namespace irbl::test {

class AllocGuard {
 public:
  AllocGuard();
  ~AllocGuard();
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;
  /// operator new calls by this thread since this guard was made.
  [[nodiscard]] std::uint64_t allocations() const;
  /// Bytes requested by those calls.
  [[nodiscard]] std::uint64_t bytes() const;

 private:
  std::uint64_t start_count_;
  std::uint64_t start_bytes_;
};

/// All operator new calls by this thread since it started (guarded or not).
std::uint64_t thread_allocations();

}  // namespace irbl::test

// Variadic so a braced block with commas can be passed as the statement.
#define IRBL_EXPECT_NO_HEAP_ALLOC(...)                                                     \
  do {                                                                                     \
    ::irbl::test::AllocGuard irbl_alloc_guard_;                                            \
    __VA_ARGS__;                                                                           \
    EXPECT_EQ(irbl_alloc_guard_.allocations(), 0u) << "heap allocations in: " #__VA_ARGS__; \
  } while (0)
