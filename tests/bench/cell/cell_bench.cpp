// Cell step benchmarks: BM_CellStep = iRBL 3D cell with 10 neighbours and 4096 obstacle
// points of a forest-like cloud (vertical trunks' surface points around the robot), default
// CellParams (CIRI, default sampling); BM_CellStep2D = the RBL-2D baseline on the same scene.
// Budget: BM_CellStep median <= 2 ms, p99 <= 4 ms (--benchmark_repetitions=20).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <vector>

#include "cell_fixtures.hpp"
#include "irbl/cell/beta_rule.hpp"
#include "irbl/cell/cell.hpp"
#include "irbl/cell/rbl2d.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::cell;

struct Scene {
  std::vector<Vec3> cloud;
  std::vector<NeighbourEstimate> neighbours;
  Vec3 p = Vec3(0, 0, 1);
  Scene() {
    cloud = test::forest_cloud(p, irbl::cap::kMaxObstaclePoints, 7.0, 0.8, 2024, 60);
    neighbours = test::neighbour_ring(p, 10, 2.0);
  }
};

// The robot alternates between a few nearby positions so CIRI's seed and the sampled cell vary.
template <typename CellT>
void run(benchmark::State& state, const CellParams& params) {
  static const Scene scene;
  auto cell = std::make_unique<CellT>();
  CellInput in;
  in.heading = Vec3(1, 0.2, 0).normalized();
  in.neighbours = scene.neighbours;
  in.obstacle_points = scene.cloud;
  in.waypoint = Vec3(20, 3, 1);
  CellOutput out;
  std::size_t k = 0;
  std::uint64_t samples = 0;
  std::uint64_t faces = 0;
  std::uint64_t failures = 0;
  std::uint64_t evals = 0;
  std::uint64_t ciri_iters = 0;
  // Per-step wall time and thread CPU time (the VM is shared: wall includes preemption by others).
  std::vector<double> step_us;
  std::vector<double> step_cpu_us;
  step_us.reserve(1 << 16);
  step_cpu_us.reserve(1 << 16);
  const auto thread_cpu_us = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
  };
  for (auto _ : state) {
    in.position = scene.p + Vec3(0.05 * static_cast<double>(k % 5), 0.03 * static_cast<double>(k % 3), 0.0);
    const double c0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const CellStatus s = cell->step(in, params, out);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_us();
    if (step_us.size() < step_us.capacity()) {
      step_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      step_cpu_us.push_back(c1 - c0);
    }
    benchmark::DoNotOptimize(out.desired_position);
    samples += out.diag.sample_count;
    faces += out.diag.face_count;
    failures += is_failure(s) ? 1U : 0U;
    evals += out.diag.centroid_evaluations;
    ciri_iters += out.diag.ciri_iterations;
    ++k;
  }
  state.counters["samples"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kAvgIterations);
  state.counters["faces"] = benchmark::Counter(static_cast<double>(faces), benchmark::Counter::kAvgIterations);
  state.counters["failures"] = benchmark::Counter(static_cast<double>(failures));
  state.counters["centroid_evals"] = benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kAvgIterations);
  state.counters["ciri_iters"] =
      benchmark::Counter(static_cast<double>(ciri_iters), benchmark::Counter::kAvgIterations);
  if (!step_us.empty()) {
    std::sort(step_us.begin(), step_us.end());
    state.counters["p50_us"] = step_us[step_us.size() / 2];
    state.counters["p99_us"] = step_us[std::min(step_us.size() - 1, step_us.size() * 99 / 100)];
    state.counters["max_us"] = step_us.back();
    std::sort(step_cpu_us.begin(), step_cpu_us.end());
    state.counters["cpu_p50_us"] = step_cpu_us[step_cpu_us.size() / 2];
    state.counters["cpu_p99_us"] = step_cpu_us[std::min(step_cpu_us.size() - 1, step_cpu_us.size() * 99 / 100)];
    state.counters["cpu_max_us"] = step_cpu_us.back();
  }
}

void BM_CellStep(benchmark::State& state) { run<Cell>(state, CellParams{}); }
void BM_CellStep2D(benchmark::State& state) { run<Rbl2dCell>(state, CellParams{}); }
// Same scene with the separating-plane fallback for C (for comparison).
void BM_CellStepSeparatingPlanes(benchmark::State& state) {
  CellParams p;
  p.obstacle_set = ObstacleSetMethod::kSeparatingHalfSpaces;
  run<Cell>(state, p);
}

// Worst case for the sampling: open space (no obstacle point, neighbours 4 m away): B is most of
// the 5 m ball, so the grid is coarsened to the sample capacity.
void BM_CellStepOpenSpace(benchmark::State& state) {
  static const std::vector<NeighbourEstimate> far = test::neighbour_ring(Vec3(0, 0, 1), 10, 4.0);
  auto cell = std::make_unique<Cell>();
  CellInput in;
  in.heading = Vec3::UnitX();
  in.neighbours = far;
  in.waypoint = Vec3(20, 3, 1);
  CellOutput out;
  std::size_t k = 0;
  std::uint64_t samples = 0;
  for (auto _ : state) {
    in.position = Vec3(0.05 * static_cast<double>(k % 5), 0.0, 1.0);
    (void)cell->step(in, CellParams{}, out);
    benchmark::DoNotOptimize(out.desired_position);
    samples += out.diag.sample_count;
    ++k;
  }
  state.counters["samples"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kAvgIterations);
}

// Worst case for eq. (6): a large cell (open space) whose centroid is pressed against a near
// neighbour's face toward the waypoint, so the beta_min search runs over ~12k samples every step.
void BM_CellStepBetaMinSearch(benchmark::State& state) {
  static const std::vector<NeighbourEstimate> near = {{Vec3(1.2, 0.1, 1.0), 0.2}};
  auto cell = std::make_unique<Cell>();
  CellInput in;
  in.heading = Vec3::UnitX();
  in.neighbours = near;
  in.waypoint = Vec3(20, 0, 1);
  CellOutput out;
  std::size_t k = 0;
  std::uint64_t samples = 0;
  std::uint64_t evals = 0;
  for (auto _ : state) {
    in.position = Vec3(0.01 * static_cast<double>(k % 5), 0.0, 1.0);
    (void)cell->step(in, CellParams{}, out);
    benchmark::DoNotOptimize(out.desired_position);
    samples += out.diag.sample_count;
    evals += out.diag.centroid_evaluations;
    ++k;
  }
  state.counters["samples"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kAvgIterations);
  state.counters["centroid_evals"] = benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kAvgIterations);
}

// One full eq. (6) search (default bracket and iterations) over a cell at the sample capacity: the
// worst-case extra cost of a step in which the search runs.
void BM_BetaMinSearchAtCapacity(benchmark::State& state) {
  auto samples = std::make_unique<CellSamples>();
  auto dist = std::make_unique<SampleDistances>();
  CellRegion region;
  region.center = Vec3::Zero();
  region.radius = 5.0;
  (void)samples->build(region, 0.2, 0);
  dist->compute(samples->points(), Vec3(30, 0, 0));
  const CellParams p;
  for (auto _ : state) {
    const BetaMinResult r = search_beta_min(samples->points(), *dist, region, p.d_u, p.beta_search_min,
                                            p.beta_search_max, static_cast<std::uint32_t>(p.beta_search_iterations));
    benchmark::DoNotOptimize(r.beta_min);
  }
  state.counters["samples"] = static_cast<double>(samples->size());
}

BENCHMARK(BM_CellStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BetaMinSearchAtCapacity)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CellStepBetaMinSearch)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CellStepOpenSpace)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CellStep2D)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CellStepSeparatingPlanes)->Unit(benchmark::kMicrosecond);

}  // namespace
