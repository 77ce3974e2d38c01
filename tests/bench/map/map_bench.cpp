// Map module benchmarks. Benchmarks run in registration order: BM_OctomapInsert first,
// so BM_LocalMapInsert can report its throughput ratio against OctoMap on the same scan
// (counters ratio_vs_octomap from wall time and ratio_vs_octomap_cpu from process CPU time, which
// is the stable one on a shared machine; goal >= 50).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <vector>

#include "forest.hpp"
#include "irbl/map/astar_planner.hpp"
#include "irbl/map/global_map.hpp"
#include "irbl/map/local_map.hpp"

#ifdef IRBL_BENCH_WITH_OCTOMAP
#include <octomap/octomap.h>
#endif

namespace {

using irbl::Vec3;
using namespace irbl::map;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kScanPoints = 20000;
constexpr double kMaxRange = 20.0;
const Vec3 kSensor(0.05, 0.05, 1.05);
double g_octomap_points_per_s = 0.0;      // wall clock
double g_octomap_points_per_cpu_s = 0.0;  // process CPU time (stable on a loaded machine)

const std::vector<irbl::bench::Tree>& forest() {
  static const auto trees = irbl::bench::make_forest(-30.0, 30.0, -30.0, 30.0, 3.0, 1);
  return trees;
}
const std::vector<Vec3>& scan() {
  static const std::vector<Vec3> pts = irbl::bench::forest_scan(forest(), 0.0, kSensor, kScanPoints, 2);
  return pts;
}

#ifdef IRBL_BENCH_WITH_OCTOMAP
void BM_OctomapInsert(benchmark::State& state) {
  octomap::Pointcloud cloud;
  for (const Vec3& p : scan())
    cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  octomap::OcTree tree(0.1);
  const octomap::point3d origin(static_cast<float>(kSensor.x()), static_cast<float>(kSensor.y()),
                                static_cast<float>(kSensor.z()));
  double secs = 0.0;
  double cpu = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    tree.insertPointCloud(cloud, origin, kMaxRange, false, false);
    cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    secs += std::chrono::duration<double>(Clock::now() - t0).count();
    benchmark::DoNotOptimize(tree.size());
  }
  g_octomap_points_per_s = static_cast<double>(state.iterations() * kScanPoints) / secs;
  g_octomap_points_per_cpu_s = static_cast<double>(state.iterations() * kScanPoints) / cpu;
  state.counters["points_per_s"] = g_octomap_points_per_s;
  state.counters["points_per_cpu_s"] = g_octomap_points_per_cpu_s;
  state.counters["octree_nodes"] = static_cast<double>(tree.size());
}
BENCHMARK(BM_OctomapInsert)->Unit(benchmark::kMillisecond)->Iterations(2);
#endif

// 20,000-point forest scan into the default 200 x 200 x 60 grid at 0.1 m, 20 m max range. Beams
// are cut where they leave the 20 x 20 x 6 m window (OctoMap's tree is unbounded);
// BM_LocalMapInsertWide uses a 40 x 40 x 8 m window so that nearly every beam runs its full length.
template <typename Map>
void run_local_insert(benchmark::State& state, bool early_stop = false) {
  LocalMapConfig c;
  c.resolution = 0.1;
  c.max_range = kMaxRange;
  c.early_stop_free_beams = early_stop;
  auto map = std::make_unique<Map>(c);
  (void)map->recenter(kSensor);
  const std::span<const Vec3> pts(scan().data(), scan().size());
  std::uint32_t updates = 0;
  double secs = 0.0;
  double cpu = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    const ScanInsertStats st = map->insert_scan(kSensor, pts);
    cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    secs += std::chrono::duration<double>(Clock::now() - t0).count();
    updates = st.voxel_updates;
    benchmark::DoNotOptimize(st);
  }
  const double rate = static_cast<double>(state.iterations() * kScanPoints) / secs;
  const double rate_cpu = static_cast<double>(state.iterations() * kScanPoints) / cpu;
  state.counters["points_per_s"] = rate;
  state.counters["points_per_cpu_s"] = rate_cpu;
  if (g_octomap_points_per_cpu_s > 0.0) state.counters["ratio_vs_octomap_cpu"] = rate_cpu / g_octomap_points_per_cpu_s;
  state.counters["voxel_updates"] = updates;
  state.counters["occupied_voxels"] = static_cast<double>(map->occupied_count());
  if (g_octomap_points_per_s > 0.0) state.counters["ratio_vs_octomap"] = rate / g_octomap_points_per_s;
}
void BM_LocalMapInsert(benchmark::State& state) { run_local_insert<LocalMap<>>(state); }
void BM_LocalMapInsertWide(benchmark::State& state) { run_local_insert<LocalMap<400, 400, 80>>(state); }
// The same scan with LocalMapConfig::early_stop_free_beams (the pipeline's setting): each free beam
// walks back from its end only until it meets a voxel an earlier beam cleared.
void BM_LocalMapInsertEarlyStop(benchmark::State& state) { run_local_insert<LocalMap<>>(state, true); }
void BM_LocalMapInsertWideEarlyStop(benchmark::State& state) { run_local_insert<LocalMap<400, 400, 80>>(state, true); }
BENCHMARK(BM_LocalMapInsert)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalMapInsertWide)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalMapInsertEarlyStop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalMapInsertWideEarlyStop)->Unit(benchmark::kMillisecond);

// Global map of a 40 x 40 x 8 m forest at 0.2 m (trunks occupied, everything else observed free,
// or only the trunks known), inflation 0.5 m; full replan corner to corner.
using ForestGlobal = GlobalMap<200, 200, 40, 25 * 25 * 5>;
std::unique_ptr<ForestGlobal> make_forest_global(bool free_known) {
  GlobalMapConfig gc;
  gc.origin = Vec3(0.0, 0.0, 0.0);
  gc.resolution = 0.2;
  gc.inflation_radius = 0.5;
  auto g = std::make_unique<ForestGlobal>(gc);
  const auto trees = irbl::bench::make_forest(0.0, 40.0, 0.0, 40.0, 2.5, 3);
  for (int x = 0; x < 200; ++x)
    for (int y = 0; y < 200; ++y) {
      const Vec3 c((x + 0.5) * 0.2, (y + 0.5) * 0.2, 0.0);
      bool trunk = false;
      for (const auto& t : trees)
        if (std::hypot(c.x() - t.x, c.y() - t.y) <= t.r + 0.1) trunk = true;
      for (int z = 0; z < 40; ++z) {
        const VoxelState s = (trunk || z == 0) ? VoxelState::kOccupied : VoxelState::kFree;
        if (s == VoxelState::kFree && !free_known) continue;
        (void)g->set_state(VoxelKey{x, y, z}, s);
      }
    }
  return g;
}

const ForestGlobal& forest_global(bool free_known) {
  static std::unique_ptr<ForestGlobal> maps[2];
  auto& g = maps[free_known ? 1 : 0];
  if (!g) g = make_forest_global(free_known);
  return *g;
}

void run_astar(benchmark::State& state, const ForestGlobal& g, const Vec3& start, const Vec3& goal,
               const PlannerConfig& pc) {
  static auto planner = std::make_unique<AStarPlanner<>>();
  irbl::StaticVector<Vec3, irbl::cap::kMaxPathPoints> path;
  PlanResult r;
  for (auto _ : state) {
    r = planner->plan(start, goal, g, pc, path);
    benchmark::DoNotOptimize(path.data());
  }
  state.counters["expansions"] = static_cast<double>(r.expansions);
  state.counters["path_vertices"] = static_cast<double>(path.size());
  state.counters["cost_m"] = r.cost;
  state.counters["ok"] = r.status == PlanStatus::kOk ? 1.0 : 0.0;
}
PlannerConfig weighted(benchmark::State& state) {
  PlannerConfig pc;
  pc.heuristic_weight = static_cast<double>(state.range(0)) / 100.0;
  return pc;
}
void BM_AStar(benchmark::State& state) {
  run_astar(state, forest_global(true), Vec3(1.0, 1.0, 2.0), Vec3(39.0, 39.0, 2.0), weighted(state));
}
void BM_AStarMostlyUnknown(benchmark::State& state) {
  run_astar(state, forest_global(false), Vec3(1.0, 1.0, 2.0), Vec3(39.0, 39.0, 2.0), weighted(state));
}
// Argument: heuristic weight x 100 (100 = optimal A*).
BENCHMARK(BM_AStar)
    ->Arg(100)
    ->Arg(120)
    ->Arg(150)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_AStarMostlyUnknown)
    ->Arg(100)
    ->Arg(150)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The pipeline's vertical prices (robot_pipeline.cpp: the upright MID-360's -7 deg lower edge,
// 8.14 per metre of descent; the half preset's 0 deg upper edge, 20 per metre of climb) against
// plain lengths, on a replan that must come down 1.6 m (3.6 -> 2.0 m) across the same forest,
// weight 1.5 as the pipeline plans. Argument: 0 plain, 1 priced.
void BM_AStarDescending(benchmark::State& state) {
  PlannerConfig pc;
  pc.heuristic_weight = 1.5;
  if (state.range(0) == 1) {
    pc.descent_cost_factor = 8.14;
    pc.ascent_cost_factor = 20.0;
  }
  run_astar(state, forest_global(true), Vec3(1.0, 1.0, 3.6), Vec3(39.0, 39.0, 2.0), pc);
}
BENCHMARK(BM_AStarDescending)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Occupied voxel centres within R of the robot in a local map built from 5 forest scans. The
// specified figure is R = 10 m (over kMaxObstaclePoints: nearest-M selection); the pipeline asks for
// r_s + delta = 5.2 m every scan. Argument: R in dm.
void BM_BoxQuery(benchmark::State& state) {
  const double radius = static_cast<double>(state.range(0)) / 10.0;
  LocalMapConfig c;
  c.max_range = kMaxRange;
  auto map = std::make_unique<LocalMap<>>(c);
  (void)map->recenter(kSensor);
  for (int i = 0; i < 5; ++i) {
    const Vec3 o = kSensor + Vec3(0.4 * i, -0.3 * i, 0.0);
    const auto pts = irbl::bench::forest_scan(forest(), 0.0, o, kScanPoints, 10 + static_cast<unsigned>(i));
    (void)map->insert_scan(o, std::span<const Vec3>(pts.data(), pts.size()));
  }
  auto out = std::make_unique<irbl::StaticVector<Vec3, irbl::cap::kMaxObstaclePoints>>();
  QueryResult q;
  for (auto _ : state) {
    q = map->query_occupied(kSensor, radius, *out);
    benchmark::DoNotOptimize(out->data());
  }
  state.counters["found"] = static_cast<double>(q.found);
  state.counters["returned"] = static_cast<double>(out->size());
  state.counters["occupied_total"] = static_cast<double>(map->occupied_count());
}
BENCHMARK(BM_BoxQuery)->Arg(100)->Arg(52)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Folding a full default local map into the global map (the per-update cost of the accumulation).
void BM_GlobalAccumulate(benchmark::State& state) {
  LocalMapConfig c;
  c.max_range = kMaxRange;
  auto map = std::make_unique<LocalMap<>>(c);
  (void)map->recenter(kSensor);
  (void)map->insert_scan(kSensor, std::span<const Vec3>(scan().data(), scan().size()));
  GlobalMapConfig gc;
  gc.inflation_radius = 0.5;
  auto g = std::make_unique<GlobalMap<>>(gc);
  for (auto _ : state) {
    const AccumulateStats st = g->accumulate(*map);
    benchmark::DoNotOptimize(st);
  }
}
BENCHMARK(BM_GlobalAccumulate)->Unit(benchmark::kMillisecond);

}  // namespace
