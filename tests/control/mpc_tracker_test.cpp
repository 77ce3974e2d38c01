// MpcTracker (RT backend) on its own: constraint satisfaction checked by an independent
// simulation of the returned jerks, static target without overshoot, warm == cold start,
// typed failure statuses, zero allocations.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"
#include "irbl/control/mpc_tracker.hpp"

namespace {

using namespace irbl::control;
constexpr std::size_t kN = irbl::cap::kMpcHorizon;

std::array<double, kN> jerks_of(const MpcCommand<kN>& cmd, std::size_t c) {
  std::array<double, kN> u{};
  for (std::size_t k = 0; k < kN; ++k) u[k] = k == 0 ? cmd.now[c].j : cmd.node[c][k - 1].j;
  return u;
}

// Independent simulation (closed-form polynomial of a constant-jerk segment).
double max_violation(const MpcConfig& cfg, std::size_t c, double v, double a,
                     const std::array<double, kN>& u) {
  const MpcChannelLimits& lim = cfg.channel[c].limits;
  double worst = -1e9;
  for (std::size_t k = 0; k < kN; ++k) {
    const double h = k == 0 ? cfg.dt_first : cfg.dt_rest;
    v += a * h + u[k] * h * h / 2;
    a += u[k] * h;
    worst = std::max({worst, std::fabs(v) - lim.v_max, std::fabs(a) - lim.a_max, std::fabs(u[k]) - lim.j_max});
    if (k == 0) worst = std::max(worst, std::fabs(v + lim.a_max / lim.j_max * a) - lim.v_max);
  }
  return worst;
}

class MpcTrackerTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(mpc->configure(cfg), MpcStatus::kOk); }
  MpcConfig cfg;
  std::unique_ptr<MpcTracker<kN>> mpc = std::make_unique<MpcTracker<kN>>();
  std::unique_ptr<MpcCommand<kN>> cmd = std::make_unique<MpcCommand<kN>>();
};

TEST_F(MpcTrackerTest, RandomProblemsSatisfyConstraintsAndWarmEqualsCold) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  auto warm = std::make_unique<MpcCommand<kN>>();
  for (int i = 0; i < 300; ++i) {
    MpcState s;
    for (int ax = 0; ax < 3; ++ax) {
      const double vmax = ax == 2 ? 2.0 : 5.0;
      s.a[ax] = 3.0 * uni(rng);
      s.v[ax] = std::clamp(0.8 * vmax * uni(rng), -0.8 * vmax + 0.6, 0.8 * vmax - 0.6);  // |v + 0.2 a| < v_max
      s.p[ax] = 5.0 * uni(rng);
    }
    s.heading = 3.0 * uni(rng);
    s.heading_rate = 0.5 * uni(rng);
    MpcTarget t;
    t.p = Eigen::Vector3d(20.0 * uni(rng), 20.0 * uni(rng), 5.0 * uni(rng));
    t.heading = 3.0 * uni(rng);
    mpc->reset_warm_start();
    ASSERT_EQ(mpc->solve(s, t, *cmd), MpcStatus::kOk) << i;
    // Solve again slightly perturbed, warm, then the same problem warm: must equal the cold one.
    MpcState s2 = s;
    s2.p += Eigen::Vector3d(0.05, -0.05, 0.02);
    ASSERT_EQ(mpc->solve(s2, t, *warm), MpcStatus::kOk);
    ASSERT_EQ(mpc->solve(s, t, *warm), MpcStatus::kOk);
    for (std::size_t c = 0; c < kMpcChannels; ++c) {
      const auto u = jerks_of(*cmd, c);
      const double v0 = c < 3 ? s.v[static_cast<Eigen::Index>(c)] : s.heading_rate;
      const double a0 = c < 3 ? s.a[static_cast<Eigen::Index>(c)] : s.heading_acc;
      EXPECT_LE(max_violation(cfg, c, v0, a0, u), 1e-7) << "problem " << i << " channel " << c;
      EXPECT_NEAR(warm->cost[c], cmd->cost[c], 1e-9 * (1.0 + cmd->cost[c]));
      const auto uw = jerks_of(*warm, c);
      for (std::size_t k = 0; k < kN; ++k) EXPECT_NEAR(uw[k], u[k], 1e-6);
    }
  }
}

// Closed loop on the tracker's own reference (MRS style) from rest to a static target.
// Bound: overshoot <= 5 cm past the target (any distance up to 30 m), within 1 mm after 15 s.
TEST_F(MpcTrackerTest, StaticTargetFromRestWithoutOvershoot) {
  const double dist[] = {0.3, 2.0, 10.0, 30.0};
  for (double d : dist) {
    MpcState s;
    MpcTarget t;
    t.p = Eigen::Vector3d(d, -0.5 * d, 0.2 * d);
    t.heading = 2.5;
    double max_over = 0.0;
    double max_v = 0.0;
    int recovered = 0;
    for (int k = 0; k < 1500; ++k) {
      const MpcStatus st = mpc->solve(s, t, *cmd);
      ASSERT_TRUE(st == MpcStatus::kOk || st == MpcStatus::kRecovered) << to_string(st);
      if (st == MpcStatus::kRecovered) ++recovered;
      s = cmd->next_state();
      // The recoverability row keeps every fed-back state feasible: no kRecovered, bounds hold.
      EXPECT_LE(std::fabs(s.heading_rate), cfg.channel[3].limits.v_max + 1e-7);
      EXPECT_LE(s.v.cwiseAbs().maxCoeff(), 5.0 + 1e-7);
      for (int ax = 0; ax < 3; ++ax) {
        const double dir = t.p[ax] > 0 ? 1.0 : -1.0;
        max_over = std::max(max_over, dir * (s.p[ax] - t.p[ax]));
      }
      max_over = std::max(max_over, s.heading - t.heading);
      max_v = std::max(max_v, s.v.head<2>().cwiseAbs().maxCoeff());
    }
    EXPECT_LE(max_over, 0.05) << "distance " << d;
    EXPECT_LE(max_v, 5.0 + 1e-7);
    EXPECT_EQ(recovered, 0) << "distance " << d;
    EXPECT_LE((s.p - t.p).norm(), 1e-3) << "distance " << d;
    EXPECT_NEAR(s.heading, t.heading, 1e-3);
    if (d >= 30.0) {
      EXPECT_GT(max_v, 4.9) << "a long move should reach the velocity bound";
    }
  }
}

// Horizontal norm bounds: a diagonal move from rest, closed loop on the tracker's own reference.
// Oracle: the per-axis limits alone let |a| reach sqrt(2) a_max on the diagonal (checked first,
// so the test would notice if the direction scaling did nothing); with the direction set every
// solve, |a_xy| and |v_xy| stay within sqrt(1 + kMinAxisScale^2) of the bound and the target is
// still reached.
TEST_F(MpcTrackerTest, HorizontalDirectionBoundsTheNormOnADiagonal) {
  const double a_max = cfg.channel[0].limits.a_max, v_max = cfg.channel[0].limits.v_max;
  const double slack = std::sqrt(1.0 + MpcTracker<kN>::kMinAxisScale * MpcTracker<kN>::kMinAxisScale);
  for (bool scaled : {false, true}) {
    mpc->clear_horizontal_direction();
    mpc->reset_warm_start();
    MpcState s;
    MpcTarget t;
    t.p = Eigen::Vector3d(25.0, 25.0, 0.0);
    t.heading = 0.0;
    double max_a = 0.0, max_v = 0.0;
    for (int k = 0; k < 3000; ++k) {
      if (scaled) mpc->set_horizontal_direction(t.p.x() - s.p.x(), t.p.y() - s.p.y());
      const MpcStatus st = mpc->solve(s, t, *cmd);
      ASSERT_TRUE(st == MpcStatus::kOk || st == MpcStatus::kRecovered) << to_string(st);
      s = cmd->next_state();
      max_a = std::max(max_a, s.a.head<2>().norm());
      max_v = std::max(max_v, s.v.head<2>().norm());
    }
    if (!scaled) {
      EXPECT_GT(max_a, 1.3 * a_max) << "per-axis limits should exceed the norm on a diagonal";
    } else {
      EXPECT_LE(max_a, slack * a_max + 1e-6);
      EXPECT_LE(max_v, slack * v_max + 1e-6);
      EXPECT_GT(max_a, 0.9 * a_max) << "the bound should still be used";
    }
    EXPECT_LE((s.p - t.p).norm(), 1e-2) << (scaled ? "scaled" : "per-axis");
  }
}

TEST_F(MpcTrackerTest, HeadingTargetIsUnwrapped) {
  MpcState s;
  s.heading = 3.0;
  MpcTarget t;
  t.heading = -3.0;  // 0.28 rad away across +-pi, not 6 rad
  ASSERT_EQ(mpc->solve(s, t, *cmd), MpcStatus::kOk);
  EXPECT_GT(cmd->node[3][kN - 1].p, 3.0);
  EXPECT_NEAR(cmd->node[3][kN - 1].p, 3.0 + (2.0 * M_PI - 6.0), 0.01);
}

TEST_F(MpcTrackerTest, BadInputAndNotConfiguredAreTyped) {
  MpcState s;
  MpcTarget t;
  t.p.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mpc->solve(s, t, *cmd), MpcStatus::kBadInput);
  EXPECT_EQ(cmd->channel_status[0], MpcStatus::kBadInput);
  EXPECT_EQ(cmd->channel_status[1], MpcStatus::kOk);
  for (std::size_t k = 0; k < kN; ++k) EXPECT_TRUE(std::isfinite(cmd->node[0][k].j));
  auto fresh = std::make_unique<MpcTracker<kN>>();
  EXPECT_EQ(fresh->solve(s, MpcTarget{}, *cmd), MpcStatus::kNotConfigured);
  MpcConfig bad;
  bad.channel[1].weights.r_j = 0.0;
  EXPECT_EQ(fresh->configure(bad), MpcStatus::kBadInput);
}

// With an iteration cap of 2, a far target cannot converge: the status says so and the first
// step still respects all bounds (the "feasible command" of kNotConverged).
TEST_F(MpcTrackerTest, IterationCapGivesNotConvergedAndFeasibleFirstStep) {
  MpcConfig capped = cfg;
  capped.max_iterations = 2;
  ASSERT_EQ(mpc->configure(capped), MpcStatus::kOk);
  MpcState s;
  s.v = Eigen::Vector3d(4.5, -4.5, 1.8);
  s.a = Eigen::Vector3d(3.0, -3.0, 0.0);
  MpcTarget t;
  t.p = Eigen::Vector3d(-50.0, 50.0, -20.0);
  EXPECT_EQ(mpc->solve(s, t, *cmd), MpcStatus::kNotConverged);
  for (std::size_t c = 0; c < 3; ++c) {
    const MpcChannelLimits& lim = capped.channel[c].limits;
    EXPECT_LE(std::fabs(cmd->now[c].j), lim.j_max + 1e-12);
    EXPECT_LE(std::fabs(cmd->node[c][0].a), lim.a_max + 1e-12);
    EXPECT_LE(std::fabs(cmd->node[c][0].v), lim.v_max + 1e-12);
  }
}

// Core-set version of mpc_alloc_test.cpp (which does 100,000): 3,000 solves.
TEST_F(MpcTrackerTest, NoAllocationAcross3kSolves) {
  MpcState s;
  MpcTarget t;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-10.0, 10.0);
  int not_ok = 0;
  {
    irbl::test::AllocGuard guard;
    irbl::test::EigenNoMallocScope no_malloc;
    for (int k = 0; k < 3000; ++k) {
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
