// The guards must catch a deliberate allocation (those tests expect the failure) and stay quiet on
// the fixed-capacity containers; the RT counter counts exactly what marked threads allocate.
#include "alloc_guard.hpp"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "eigen_no_malloc.hpp"
#include "irbl/hal/alloc_count.hpp"
#include "irbl/support/ring_buffer.hpp"
#include "irbl/support/spsc_queue.hpp"
#include "irbl/support/static_vector.hpp"

namespace {

// Keeps the optimiser from removing a new/delete pair (allowed since C++14).
template <typename T>
void sink(T& v) {
  asm volatile("" : : "g"(&v) : "memory");
}

TEST(AllocGuard, CountsADeliberateAllocation) {
  irbl::test::AllocGuard guard;
  std::vector<int> v(100, 1);
  sink(v);
  EXPECT_GE(guard.allocations(), 1u);
  EXPECT_GE(guard.bytes(), 100 * sizeof(int));
}

TEST(AllocGuard, NoAllocMacroFailsOnDeliberateAllocation) {
  EXPECT_NONFATAL_FAILURE(IRBL_EXPECT_NO_HEAP_ALLOC({
                            auto p = std::make_unique<double>(1.0);
                            sink(p);
                          }),
                          "heap allocations in");
}

TEST(AllocGuard, CountsOnlyTheGuardedThread) {
  std::atomic<bool> go{false};
  std::vector<int>* other = nullptr;
  std::thread t([&] {  // made before the guard: std::thread itself allocates its state
    while (!go.load()) std::this_thread::yield();
    other = new std::vector<int>(10);
  });
  {
    irbl::test::AllocGuard guard;
    go.store(true);
    t.join();
    EXPECT_EQ(guard.allocations(), 0u);
  }
  ASSERT_NE(other, nullptr);
  delete other;
}

TEST(AllocGuard, NestedGuardsCountFromTheirOwnStart) {
  irbl::test::AllocGuard outer;
  auto a = std::make_unique<int>(1);
  sink(a);
  irbl::test::AllocGuard inner;
  auto b = std::make_unique<int>(2);
  sink(b);
  EXPECT_EQ(outer.allocations(), 2u);
  EXPECT_EQ(inner.allocations(), 1u);
  EXPECT_EQ(inner.bytes(), sizeof(int));
}

// irbl-flight's "allocations after init": one process-wide count of what marked threads allocate.
TEST(RtAllocations, CountsMarkedThreadsWhileMarked) {
  namespace alloc = irbl::hal::alloc;
  const std::uint64_t before = alloc::rt_allocations();
  std::thread rt([] {
    alloc::mark_rt_thread();
    for (int i = 0; i < 3; ++i) {
      auto p = std::make_unique<int>(i);  // one operator new each
      sink(p);
    }
    alloc::unmark_rt_thread();
    auto q = std::make_unique<int>(9);  // unmarked again: not counted
    sink(q);
  });
  rt.join();
  auto unmarked = std::make_unique<int>(4);  // this thread was never marked
  sink(unmarked);
  EXPECT_EQ(alloc::rt_allocations() - before, 3u);
}

// The lockstep executive's pattern: the main thread marked only while the groups run.
TEST(RtAllocations, MarkAndUnmarkOnOneThread) {
  namespace alloc = irbl::hal::alloc;
  const std::uint64_t before = alloc::rt_allocations();
  alloc::mark_rt_thread();
  auto a = std::make_unique<int>(1);
  auto b = std::make_unique<int>(2);
  alloc::unmark_rt_thread();
  auto c = std::make_unique<int>(3);
  sink(a);
  sink(b);
  sink(c);
  EXPECT_EQ(alloc::rt_allocations() - before, 2u);
}

TEST(AllocGuard, PassesOnFixedCapacityContainers) {
  IRBL_EXPECT_NO_HEAP_ALLOC({
    irbl::StaticVector<Eigen::Vector3d, 128> sv;
    for (int i = 0; i < 200; ++i) (void)sv.push_back(Eigen::Vector3d::Constant(i));
    irbl::RingBuffer<int, 32> ring;
    for (int i = 0; i < 100; ++i) ring.push_overwrite(i);
    static irbl::SpscQueue<int, 16> q;
    int out = 0;
    for (int i = 0; i < 100; ++i) {
      (void)q.try_push(i);
      (void)q.try_pop(out);
    }
    sink(sv);
    sink(ring);
  });
}

TEST(EigenNoMalloc, FixedSizeMathIsAllowed) {
  if (!irbl::test::kEigenMallocCheck) GTEST_SKIP() << "build without EIGEN_RUNTIME_NO_MALLOC";
  irbl::test::EigenNoMallocScope scope;
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Identity() * 2.0;
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Ones();
  Eigen::Matrix<double, 6, 1> x = m.ldlt().solve(b);
  EXPECT_NEAR(x.sum(), 3.0, 1e-12);
}

TEST(EigenNoMallocDeathTest, CatchesADynamicAllocation) {
  if (!irbl::test::kEigenMallocCheck) GTEST_SKIP() << "build without EIGEN_RUNTIME_NO_MALLOC";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        irbl::test::EigenNoMallocScope scope;
        Eigen::MatrixXd big(50, 50);  // dynamic size: heap
        big.setOnes();
        sink(big);
      },
      "malloc");
}

}  // namespace
