#include "irbl/support/self_check.hpp"

#include <gtest/gtest.h>

#include "alloc_guard.hpp"

TEST(CoreSelfCheck, AllChecksPassWithoutHeap) {
  irbl::test::AllocGuard guard;
  const irbl::SelfCheckReport r = irbl::run_core_self_check();
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GE(r.checks_run, 7u);
  EXPECT_TRUE(r.ok()) << r.first_failure;
}
