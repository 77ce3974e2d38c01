// Zero heap allocations (operator new and Eigen) across 1,000 scan insertions, accumulations,
// replans, waypoint selections and obstacle queries after init.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"
#include "irbl/map/global_map.hpp"
#include "irbl/map/local_map.hpp"
#include "irbl/map/replanner.hpp"
#include "irbl/map/voxel_travel_world.hpp"
#include "irbl/map/waypoint.hpp"

namespace {

using irbl::StaticVector;
using irbl::Vec3;
using namespace irbl::map;

TEST(MapAllocation, NoHeapAfterInit) {
  LocalMapConfig lc;
  lc.max_range = 3.0;
  auto local = std::make_unique<LocalMap<32, 32, 16>>(lc);
  GlobalMapConfig gc;
  gc.origin = Vec3(-2.0, -4.0, -1.2);
  gc.inflation_radius = 0.3;
  auto global = std::make_unique<GlobalMap<64, 40, 12, 128>>(gc);
  ReplanConfig rc;
  rc.period_s = 0.0;                   // a replan every step
  rc.planner.unknown_cost_factor = 1.0;  // keeps each replan short (the map is mostly unknown)
  auto replanner = std::make_unique<Replanner<20000, 256>>(rc);
  auto obstacles = std::make_unique<StaticVector<Vec3, irbl::cap::kMaxObstaclePoints>>();
  // Scans precomputed at init: a ring of returns on "trees" plus ground.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<Vec3>> scans(10);
  for (auto& s : scans) {
    for (int i = 0; i < 100; ++i) s.push_back(Vec3(u(rng) * 2.5, u(rng) * 2.5, -0.5 + 0.2 * u(rng)));
  }
  const std::vector<NeighbourSphere> nb{{Vec3(1.0, 1.0, 0.0), 0.3}};
  const Vec3 goal(8.0, 0.0, 0.0);
  std::size_t replans = 0, hits = 0;
  double tau = 0.0;
  {
    irbl::test::EigenNoMallocScope no_eigen;
    irbl::test::AllocGuard guard;
    for (int step = 0; step < 1000; ++step) {
      const Vec3 robot(-1.0 + 0.008 * step, 0.3 * std::sin(0.01 * step), 0.0);
      ASSERT_EQ(local->recenter(robot), MapStatus::kOk);
      std::vector<Vec3>& scan = scans[static_cast<std::size_t>(step) % scans.size()];
      const auto st = local->insert_scan(robot, std::span<const Vec3>(scan.data(), scan.size()), nb);
      ASSERT_EQ(st.status, MapStatus::kOk);
      hits += st.hits;
      if (step % 10 == 0) {
        ASSERT_EQ(global->accumulate(*local).status, MapStatus::kOk);
      }
      const auto o = replanner->update(0.01 * step, robot, goal, *global);
      if (o.replanned) ++replans;
      const auto wp = select_waypoint(replanner->path().span(), robot, WaypointConfig{}, *global);
      (void)wp;
      if (step % 10 == 0) (void)local->query_occupied(robot, 1.0, *obstacles);
    }
    const VoxelTravelWorld<GlobalMap<64, 40, 12, 128>> world(*global);
    TraversabilityConfig tc;
    tc.region_min = Vec3(-2.0, -4.0, -1.2);
    tc.region_max = Vec3(10.0, 4.0, 1.2);
    tc.trials = 50;
    tau = traversability(world, tc).tau;
    EXPECT_EQ(guard.allocations(), 0u);
  }
  EXPECT_GE(replans, 1000u);
  EXPECT_GT(hits, 500u);
  EXPECT_GT(tau, 0.0);
}

}  // namespace
