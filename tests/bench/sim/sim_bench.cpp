// Simulator sensing costs. BM_LidarFrame: one 10 Hz frame at 40,000 pts/s (4,000 rays) from a
// robot in a generated forest (tau ~ 8.67 at delta 0.2) with 4 other robots in view; for a
// 10-robot run at >= 10x real time the budget is 10 robots x 10 Hz x 10 = 1,000 frames per
// wall second on the machine.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "irbl/estimation/marker_detector.hpp"
#include "irbl/estimation/neighbour_tracker.hpp"
#include "irbl/models/lidar_sim.hpp"
#include "irbl/models/ray_fan.hpp"
#include "irbl/models/traversability_mc.hpp"
#include "irbl/models/world_generators.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::models;

// A generated world of seed 1; density <= 0 keeps the generator's tuned default.
World generated(Scenario scenario, std::size_t robots, double density) {
  GeneratorParams p;
  p.scenario = scenario;
  p.robots = robots;
  p.seed = 1;
  if (density > 0.0) {
    p.density = density;
    p.final_trials = 200;
  }
  return generate_world(p);
}

const World& forest() {
  static const World w = generated(Scenario::kForest, 5, 0.0);
  return w;
}

void BM_LidarFrame(benchmark::State& state) {
  const World& w = forest();
  LidarConfig cfg;
  cfg.points_per_second = static_cast<double>(state.range(0));
  LidarSim lidar(cfg);
  auto scan = std::make_unique<LidarScan>();
  const RobotMarker others[4] = {{Vec3(-15, 3, 2), 0.2, 230}, {Vec3(-14, -3, 2), 0.2, 230}, {Vec3(-12, 1, 2), 0.2, 230},
                                 {Vec3(-10, -1, 2), 0.2, 230}};
  std::size_t returns = 0;
  double x = -15.0;
  for (auto _ : state) {
    (void)lidar.scan(w, Vec3(x, 0.0, 2.0), Eigen::Quaterniond::Identity(), others, 0, scan.get());
    returns += scan->size;
    x = x > 15.0 ? -15.0 : x + 0.05;  // walk through the forest
    benchmark::DoNotOptimize(scan->size);
  }

  state.counters["rays"] = static_cast<double>(lidar.rays_per_frame());
  state.counters["returns"] = static_cast<double>(returns) / static_cast<double>(state.iterations());
  state.counters["obstacles"] = static_cast<double>(w.obstacles().size());
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarFrame)->Arg(40000)->Arg(200000)->Unit(benchmark::kMicrosecond);

void BM_LidarFrameGridCell(benchmark::State& state) {  // grid cell edge in cm
  World w = forest();
  w.build_index(static_cast<double>(state.range(0)) / 100.0);
  LidarSim lidar;
  auto scan = std::make_unique<LidarScan>();
  double x = -15.0;
  for (auto _ : state) {
    (void)lidar.scan(w, Vec3(x, 0.0, 2.0), Eigen::Quaterniond::Identity(), {}, 0, scan.get());
    x = x > 15.0 ? -15.0 : x + 0.05;
    benchmark::DoNotOptimize(scan->size);
  }
}
BENCHMARK(BM_LidarFrameGridCell)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMicrosecond);

const World& crossing_obstacles() {
  static const World w = generated(Scenario::kCrossingObstacles, 10, 9.4);  // as Table 3's tau 6.56 world: 30 obstacles
  return w;
}

// One frame's 4,000 rays (the MID-360 pattern) from a robot walking through the world: the world's
// 3-D grid walk (World::raycast) against the per-frame azimuth bins (RayFan, built every frame as
// LidarSim does). Arg 0: 0 forest (~700 obstacles), 1 crossing with obstacles (30). The hits are
// equal (ray_fan_test.cpp); the counter says how many rays hit an obstacle.
void BM_FrameRaycast(benchmark::State& state, bool fan) {
  const World& w = state.range(0) == 0 ? forest() : crossing_obstacles();
  const LidarSim pattern;
  std::vector<Vec3> dirs;
  for (std::uint64_t n = 0; n < 4000; ++n) dirs.push_back(pattern.pattern_direction(n));
  auto rf = std::make_unique<RayFan>();
  double x = -15.0;
  std::size_t hits = 0;
  for (auto _ : state) {
    const Vec3 o(x, 0.0, 2.0);
    if (fan) rf->build(w, o, 40.0);
    for (const Vec3& d : dirs) {
      const RayHit h = fan ? rf->raycast(w, d, 40.0) : w.raycast(o, d, 40.0);
      hits += h.obstacle >= 0 ? 1 : 0;
    }
    x = x > 15.0 ? -15.0 : x + 0.05;
  }
  state.counters["obstacle_hits"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
  state.counters["obstacles"] = static_cast<double>(w.obstacles().size());
}
BENCHMARK_CAPTURE(BM_FrameRaycast, grid, false)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FrameRaycast, fan, true)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_WorldDistance(benchmark::State& state) {
  const World& w = forest();
  SimRng rng(2);
  double acc = 0.0;
  for (auto _ : state) {
    acc += w.distance(Vec3(rng.uniform(-15, 15), rng.uniform(-15, 15), 2.0));
  }
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_WorldDistance);

void BM_DetectAndTrack(benchmark::State& state) {
  const World& w = forest();
  LidarSim lidar;
  auto scan = std::make_unique<LidarScan>();
  const RobotMarker others[4] = {{Vec3(-13, 3, 2), 0.2, 230}, {Vec3(-14, -3, 2), 0.2, 230}, {Vec3(-12, 1, 2), 0.2, 230},
                                 {Vec3(-10, -1, 2), 0.2, 230}};
  (void)lidar.scan(w, Vec3(-16, 0.0, 2.0), Eigen::Quaterniond::Identity(), others, 0, scan.get());
  auto det = std::make_unique<irbl::estimation::MarkerDetector>();
  irbl::estimation::NeighbourTracker tracker;
  irbl::estimation::MarkerDetections dets;
  double t = 0.0;
  for (auto _ : state) {
    (void)det->detect(scan->world_points(), scan->sensor_position, &dets);
    (void)tracker.update(t, dets.span());
    t += 0.1;
  }
  state.counters["detections"] = static_cast<double>(dets.size());
}
BENCHMARK(BM_DetectAndTrack)->Unit(benchmark::kMicrosecond);

void BM_TauEstimate(benchmark::State& state) {
  const World& w = forest();
  GeneratorParams p;
  p.scenario = Scenario::kForest;
  const TauConfig cfg = tau_config_for(p, 2000);
  for (auto _ : state) benchmark::DoNotOptimize(estimate_traversability(w, cfg).tau);
}
BENCHMARK(BM_TauEstimate)->Unit(benchmark::kMillisecond);

}  // namespace
