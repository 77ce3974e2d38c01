// Zero heap allocations across 100,000 MpcTracker solves (every solve = all 4 channels), closed
// loop on the tracker's own state with a target that jumps every 3 s. Host-only (label unit):
// ~12 s in Debug+ASan, too long for the qemu core set.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"
#include "irbl/control/mpc_tracker.hpp"

namespace {

using namespace irbl::control;
constexpr std::size_t kN = irbl::cap::kMpcHorizon;

struct MpcAlloc : ::testing::Test {
  void SetUp() override { ASSERT_EQ(mpc->configure(cfg), MpcStatus::kOk); }
  MpcConfig cfg;
  std::unique_ptr<MpcTracker<kN>> mpc = std::make_unique<MpcTracker<kN>>();
  std::unique_ptr<MpcCommand<kN>> cmd = std::make_unique<MpcCommand<kN>>();
};

TEST_F(MpcAlloc, NoAllocationAcross100kSolves) {
  MpcState s;
  MpcTarget t;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-10.0, 10.0);
  int not_ok = 0;
  {
    irbl::test::AllocGuard guard;
    irbl::test::EigenNoMallocScope no_malloc;
    for (int k = 0; k < 100000; ++k) {
      if (k % 300 == 0) t.p = Eigen::Vector3d(uni(rng), uni(rng), 0.3 * uni(rng));
      const MpcStatus st = mpc->solve(s, t, *cmd);
      if (st != MpcStatus::kOk && st != MpcStatus::kRecovered) ++not_ok;
      s = cmd->next_state();
    }
    EXPECT_EQ(guard.allocations(), 0u);
  }
  EXPECT_EQ(not_ok, 0);
}

}  // namespace
