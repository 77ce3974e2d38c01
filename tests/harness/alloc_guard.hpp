#pragma once
// Allocation guard for tests: every test executable links irbl_alloc_count (hal/alloc_count), the
// replaced global operator new/delete that counts each thread's heap allocations. An AllocGuard
// counts the current thread's allocations while it lives. Wrap any region that must not allocate:
//
//   irbl::test::AllocGuard guard;
//   for (int i = 0; i < 10000; ++i) pipeline.step(...);
//   EXPECT_EQ(guard.allocations(), 0u);
//
// or use IRBL_EXPECT_NO_HEAP_ALLOC(statement).
#include <gtest/gtest.h>

#include "irbl/hal/alloc_count.hpp"

namespace irbl::test {

/// allocations(): operator new calls by this thread since the guard was made; bytes(): their sizes.
using AllocGuard = hal::alloc::ThreadScope;
/// All operator new calls by this thread since it started (guarded or not).
using hal::alloc::thread_allocations;

}  // namespace irbl::test

// Variadic so a braced block with commas can be passed as the statement.
#define IRBL_EXPECT_NO_HEAP_ALLOC(...)                                                      \
  do {                                                                                      \
    ::irbl::test::AllocGuard irbl_alloc_guard_;                                             \
    __VA_ARGS__;                                                                            \
    EXPECT_EQ(irbl_alloc_guard_.allocations(), 0u) << "heap allocations in: " #__VA_ARGS__; \
  } while (0)
