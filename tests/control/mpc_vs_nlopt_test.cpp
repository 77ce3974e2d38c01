// RT MPC backend vs the NLopt SLSQP reference on random feasible states and targets.
// Oracle: NLopt on the same problem; cost and violation evaluated by the reference's own
// simulation (mpc_reference_cost / mpc_reference_violation), not by either solver's algebra.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>

#include "irbl/control/mpc_tracker.hpp"
#include "irbl/reference/mpc_nlopt.hpp"

namespace {

using namespace irbl::control;
using irbl::reference::mpc_reference_cost;
using irbl::reference::mpc_reference_violation;


// Random initial state inside the set the tracker keeps its states in (mpc_types.hpp):
// |a0| <= 0.9 a_max, |v0| <= 0.9 v_max, |v0 + (a_max / j_max) a0| <= 0.9 v_max.
MpcAxisState random_state(std::mt19937& rng, const MpcChannelLimits& lim) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (;;) {
    const double a = 0.9 * lim.a_max * uni(rng);
    const double v = 0.9 * lim.v_max * uni(rng);
    const double v_peak = v + lim.a_max / lim.j_max * a;
    if (std::fabs(v_peak) <= 0.9 * lim.v_max) return MpcAxisState{10.0 * uni(rng), v, a};
  }
}

// kProblems random problems, one random channel each, horizon kN.
template <std::size_t kN>
void compare_on_random_problems(int kProblems, std::uint32_t seed) {
  const MpcConfig cfg;
  auto rt = std::make_unique<MpcTracker<kN>>();
  ASSERT_EQ(rt->configure(cfg), MpcStatus::kOk);
  auto cmd = std::make_unique<MpcCommand<kN>>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int compared = 0;
  double worst_rel = 0.0;
  for (int i = 0; i < kProblems; ++i) {
    const std::size_t c = static_cast<std::size_t>(i % 4);
    const MpcChannelLimits& lim = cfg.channel[c].limits;
    const MpcAxisState x0 = random_state(rng, lim);
    // targets from next to the state to far away (saturating velocity for seconds)
    const double dist = (i % 3 == 0 ? 0.5 : (i % 3 == 1 ? 5.0 : 25.0)) * uni(rng);
    const double target = c == 3 ? x0.p + 3.0 * uni(rng) : x0.p + dist;
    MpcState s;
    MpcTarget t;
    if (c < 3) {
      s.p[static_cast<Eigen::Index>(c)] = x0.p;
      s.v[static_cast<Eigen::Index>(c)] = x0.v;
      s.a[static_cast<Eigen::Index>(c)] = x0.a;
      t.p[static_cast<Eigen::Index>(c)] = target;
    } else {
      s.heading = x0.p;  // heading within +-10 rad: the solver unwraps the target
      s.heading_rate = x0.v;
      s.heading_acc = x0.a;
      t.heading = target;
    }
    rt->reset_warm_start();
    (void)rt->solve(s, t, *cmd);
    ASSERT_EQ(cmd->channel_status[c], MpcStatus::kOk) << "problem " << i;
    std::array<double, kN> u_rt{};
    for (std::size_t k = 0; k < kN; ++k) u_rt[k] = k == 0 ? cmd->now[c].j : cmd->node[c][k - 1].j;
    const double tgt_unwrapped = c == 3 ? x0.p + mpc_wrap_angle(target - x0.p) : target;
    std::array<double, kN> u_nl{};
    irbl::reference::NloptMpcInfo info;
    const MpcStatus sn = irbl::reference::nlopt_mpc_solve_channel(cfg, c, kN, x0, tgt_unwrapped, u_nl.data(), info);
    ASSERT_NE(sn, MpcStatus::kInfeasible) << "problem " << i;
    EXPECT_LE(mpc_reference_violation(cfg, c, kN, x0, u_rt.data()), 1e-7) << "RT, problem " << i;
    EXPECT_EQ(u_rt[0], u_rt[1]) << "move blocking";
    EXPECT_LE(mpc_reference_violation(cfg, c, kN, x0, u_nl.data()), 1e-6) << "NLopt, problem " << i;
    const double j_rt = mpc_reference_cost(cfg, c, kN, x0, tgt_unwrapped, u_rt.data());
    const double j_nl = mpc_reference_cost(cfg, c, kN, x0, tgt_unwrapped, u_nl.data());
    EXPECT_NEAR(j_rt, cmd->cost[c], 1e-9 * (1.0 + j_rt));
    const double diff = std::fabs(j_rt - j_nl);
    const double rel = diff / std::max(std::fabs(j_nl), 1e-12);
    worst_rel = std::max(worst_rel, std::min(rel, diff * 1e2));
    EXPECT_TRUE(rel <= 1e-4 || diff <= 1e-6) << "problem " << i << " channel " << c << " rt " << j_rt << " nlopt "
                                             << j_nl << " nlopt result " << info.nlopt_result;
    ++compared;
  }
  EXPECT_EQ(compared, kProblems);
  std::printf("N = %zu: %d problems, worst relative cost difference: %.3g\n", kN, kProblems, worst_rel);
}

// SLSQP needs ~0.1 s per 40-step channel problem (with restarts), so the default horizon gets
// 250 problems and a 16-step instantiation of the same code gets 1000 (1250 in all).
TEST(MpcVsNlopt, DefaultHorizon250RandomProblems) {
  compare_on_random_problems<irbl::cap::kMpcHorizon>(250, 12345);
}

TEST(MpcVsNlopt, Horizon16With1000RandomProblems) {
  compare_on_random_problems<16>(1000, 777);
}

}  // namespace
