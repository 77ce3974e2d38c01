// bench_control: the RT MPC backend vs the NLopt reference on the same random problems (all four
// channels per solve call), plus the attitude-rate pieces (SE(3) step, mixer, Mahony update).
// Per-problem medians are reported as counters (median_us); BM_MpcNlopt also reports
// ratio_vs_rt = median(NLopt) / median(RT).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "irbl/control/mixer.hpp"
#include "irbl/control/mpc_tracker.hpp"
#include "irbl/control/se3_controller.hpp"
#include "irbl/estimation/mahony_filter.hpp"
#include "irbl/reference/mpc_nlopt.hpp"

namespace {

using namespace irbl::control;
constexpr std::size_t kN = irbl::cap::kMpcHorizon;
constexpr int kProblems = 1000;
constexpr int kNloptProblems = 100;  // subset: NLopt needs tens of ms per problem

struct Problem {
  MpcState x;
  MpcTarget t;
};

const std::vector<Problem>& problems() {
  static const std::vector<Problem> set = [] {
    std::vector<Problem> v;
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    const MpcConfig cfg;
    auto axis = [&](const MpcChannelLimits& lim, double& p, double& vel, double& acc) {
      for (;;) {
        acc = 0.9 * lim.a_max * uni(rng);
        vel = 0.9 * lim.v_max * uni(rng);
        if (std::fabs(vel + lim.a_max / lim.j_max * acc) <= 0.9 * lim.v_max) break;
      }
      p = 5.0 * uni(rng);
    };
    for (int i = 0; i < kProblems; ++i) {
      Problem pr;
      for (int c = 0; c < 3; ++c) axis(cfg.channel[static_cast<std::size_t>(c)].limits, pr.x.p[c], pr.x.v[c], pr.x.a[c]);
      axis(cfg.channel[3].limits, pr.x.heading, pr.x.heading_rate, pr.x.heading_acc);
      pr.t.p = pr.x.p + Eigen::Vector3d(20.0 * uni(rng), 20.0 * uni(rng), 5.0 * uni(rng));
      pr.t.heading = 3.14 * uni(rng);
      v.push_back(pr);
    }
    return v;
  }();
  return set;
}

double g_rt_median_us = 0.0;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

template <typename Solve>
double time_all(int count, Solve&& solve, std::vector<double>& us) {
  us.clear();
  for (int i = 0; i < count; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    solve(i);
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return median(us);
}

// Cold start per problem (the problems are unrelated): the honest per-solve cost.
void BM_MpcRt(benchmark::State& state) {
  auto mpc = std::make_unique<MpcTracker<kN>>();
  if (mpc->configure(MpcConfig{}) != MpcStatus::kOk) state.SkipWithError("configure");
  auto cmd = std::make_unique<MpcCommand<kN>>();
  const auto& set = problems();
  std::vector<double> us;
  us.reserve(kProblems);
  int not_ok = 0;
  double med = 0.0, worst = 0.0;
  for (auto _ : state) {
    med = time_all(kProblems, [&](int i) {
      mpc->reset_warm_start();
      if (mpc->solve(set[static_cast<std::size_t>(i)].x, set[static_cast<std::size_t>(i)].t, *cmd) != MpcStatus::kOk) ++not_ok;
      benchmark::DoNotOptimize(cmd->now[0].j);
    }, us);
    worst = *std::max_element(us.begin(), us.end());
  }
  g_rt_median_us = med;
  state.counters["median_us"] = med;
  state.counters["max_us"] = worst;
  state.counters["not_ok"] = not_ok;
  state.counters["problems"] = kProblems;
}
BENCHMARK(BM_MpcRt)->Unit(benchmark::kMillisecond);

// Closed loop at 100 Hz on the tracker's own state (warm start: the flight use).
void BM_MpcRtWarmClosedLoop(benchmark::State& state) {
  auto mpc = std::make_unique<MpcTracker<kN>>();
  if (mpc->configure(MpcConfig{}) != MpcStatus::kOk) state.SkipWithError("configure");
  auto cmd = std::make_unique<MpcCommand<kN>>();
  const auto& set = problems();
  MpcState x;
  std::size_t k = 0;
  for (auto _ : state) {
    const MpcTarget& t = set[(k / 300) % set.size()].t;
    benchmark::DoNotOptimize(mpc->solve(x, t, *cmd));
    x = cmd->next_state();
    ++k;
  }
}
BENCHMARK(BM_MpcRtWarmClosedLoop)->Unit(benchmark::kMicrosecond);

void BM_MpcNlopt(benchmark::State& state) {
  irbl::reference::NloptMpcTracker<kN> nl{MpcConfig{}};
  auto cmd = std::make_unique<MpcCommand<kN>>();
  const auto& set = problems();
  std::vector<double> us;
  double med = 0.0;
  for (auto _ : state) {
    med = time_all(kNloptProblems, [&](int i) {
      (void)nl.solve(set[static_cast<std::size_t>(i)].x, set[static_cast<std::size_t>(i)].t, *cmd);
      benchmark::DoNotOptimize(cmd->now[0].j);
    }, us);
  }
  state.counters["median_us"] = med;
  state.counters["problems"] = kNloptProblems;
  if (g_rt_median_us > 0.0) state.counters["ratio_vs_rt"] = med / g_rt_median_us;
}
BENCHMARK(BM_MpcNlopt)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Se3Step(benchmark::State& state) {
  Se3Controller se3;
  if (se3.configure(Se3Params{}) != Se3Status::kOk) state.SkipWithError("configure");
  Se3Reference ref;
  ref.p = Eigen::Vector3d(1.0, 2.0, 3.0);
  ref.a = Eigen::Vector3d(0.5, -0.3, 0.1);
  ref.j = Eigen::Vector3d(1.0, 0.0, -1.0);
  ref.heading = 0.7;
  Se3State st;
  st.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 1, 0).normalized()));
  st.w = Eigen::Vector3d(0.1, -0.2, 0.3);
  Se3Output out;
  double k = 0.0;
  for (auto _ : state) {
    st.p.x() = 1e-6 * k;
    k += 1.0;
    benchmark::DoNotOptimize(se3.update(ref, st, out));
    benchmark::DoNotOptimize(out.torque);
  }
}
BENCHMARK(BM_Se3Step);

void BM_MixerMix(benchmark::State& state) {
  Mixer mixer;
  if (mixer.configure(MotorGeometry::quad_x(0.25, 12.0, 0.016)) != MixerStatus::kOk) state.SkipWithError("configure");
  MixerOutput o;
  double k = 0.0;
  for (auto _ : state) {
    k += 1.0;
    benchmark::DoNotOptimize(mixer.mix(40.0, Eigen::Vector3d(2.0 + 1e-9 * k, -1.0, 0.3), o));  // saturated path
  }
}
BENCHMARK(BM_MixerMix);

void BM_MahonyImuUpdate(benchmark::State& state) {
  irbl::estimation::MahonyFilter f;
  if (f.configure(irbl::estimation::MahonyConfig{}) != irbl::estimation::EstimatorStatus::kOk) state.SkipWithError("cfg");
  f.reset(Eigen::Quaterniond::Identity());
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.update_imu(Eigen::Vector3d(0.01, 0.02, 0.03), Eigen::Vector3d(0.1, 0.2, 9.8), 0.0025));
  }
}
BENCHMARK(BM_MahonyImuUpdate);

}  // namespace
