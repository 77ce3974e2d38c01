// Cell step benchmarks (issue 3): BM_CellStep = iRBL 3D cell with 10 neighbours and 4096 obstacle
// points of a forest-like cloud (vertical trunks' surface points around the robot), default
// CellParams (CIRI, default sampling); BM_CellStep2D = the RBL-2D baseline on the same scene.
// Budget (issue 3): BM_CellStep median <= 2 ms, p99 <= 4 ms (--benchmark_repetitions=20).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "cell_fixtures.hpp"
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
  for (auto _ : state) {
    in.position = scene.p + Vec3(0.05 * static_cast<double>(k % 5), 0.03 * static_cast<double>(k % 3), 0.0);
    const CellStatus s = cell->step(in, params, out);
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
  state.counters["ciri_iters"] = benchmark::Counter(static_cast<double>(ciri_iters), benchmark::Counter::kAvgIterations);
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

BENCHMARK(BM_CellStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CellStepOpenSpace)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CellStep2D)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CellStepSeparatingPlanes)->Unit(benchmark::kMicrosecond);

}  // namespace
