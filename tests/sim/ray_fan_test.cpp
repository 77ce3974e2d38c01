// RayFan against its oracle, the world's grid raycast (World::raycast, itself checked against brute
// force in world_test.cpp): the same hit (t bit for bit, obstacle, reflectivity) for every ray of
// a frame, in a forest, a crossing with few obstacles, and from origins inside an obstacle's
// footprint (under a canopy, inside a trunk), where the obstacle is in every azimuth bin.
#include "irbl/models/ray_fan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "irbl/models/sim_rng.hpp"
#include "irbl/models/world.hpp"
#include "irbl/models/world_generators.hpp"
#include "sim_test_worlds.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::models;

using sim_test::generated;
using sim_test::random_unit;

// Every ray of `rays` frames from random origins: the fan's hit equals the grid's.
int expect_same_hits(const World& w, SimRng& rng, int frames, int rays, double z_lo, double z_hi) {
  auto fan = std::make_unique<RayFan>();
  const double reach = 40.0;
  int obstacle_hits = 0;
  for (int f = 0; f < frames; ++f) {
    const Vec3 o(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(z_lo, z_hi));
    fan->build(w, o, reach);
    EXPECT_TRUE(fan->binned());
    for (int k = 0; k < rays; ++k) {
      const Vec3 d = random_unit(rng);
      const RayHit want = w.raycast(o, d, reach);
      const RayHit got = fan->raycast(w, d, reach);
      if (got.t != want.t || got.obstacle != want.obstacle || got.reflectivity != want.reflectivity) {
        ADD_FAILURE() << "frame " << f << " ray " << k << ": t " << got.t << " vs " << want.t << ", obstacle "
                      << got.obstacle << " vs " << want.obstacle;
        return -1;
      }
      obstacle_hits += want.obstacle >= 0 ? 1 : 0;
    }
  }
  return obstacle_hits;
}

TEST(RayFan, ForestHitsEqualTheGridRaycast) {
  World w = generated(Scenario::kForest, 11, 4.0);
  ASSERT_GT(w.obstacles().size(), 100u);
  SimRng rng(21);
  EXPECT_GT(expect_same_hits(w, rng, 40, 500, 0.5, 12.0), 3000);
}

TEST(RayFan, CrossingWithFewObstaclesHitsEqualTheGridRaycast) {
  World w = generated(Scenario::kCrossingObstacles, 3, 9.0);
  ASSERT_GT(w.obstacles().size(), 5u);
  ASSERT_LT(w.obstacles().size(), 200u);
  SimRng rng(22);
  EXPECT_GT(expect_same_hits(w, rng, 40, 500, 0.5, 4.0), 500);
}

TEST(RayFan, OriginsInsideAFootprintSeeTheObstacleInEveryDirection) {
  // A canopy sphere above the origin and a trunk around it: both contain the origin's x-y, so
  // rays in every azimuth (and straight up or down) may hit them.
  World w;
  w.add(Obstacle::sphere(Vec3(0.3, -0.2, 6.0), 2.0, 90.0));
  w.add(Obstacle::cylinder(5.0, 5.0, 0.0, 8.0, 0.4, 40.0));
  w.add(Obstacle::box(Vec3(-3.0, -3.0, 0.0), Vec3(-2.0, 3.0, 3.0), 60.0));
  w.build_index();
  auto fan = std::make_unique<RayFan>();
  SimRng rng(23);
  int canopy = 0;
  for (const Vec3& o : {Vec3(0.0, 0.0, 2.0), Vec3(5.1, 4.9, 2.0) /* inside the trunk */, Vec3(-2.5, 0.0, 1.0)}) {
    fan->build(w, o, 40.0);
    ASSERT_TRUE(fan->binned());
    for (int k = 0; k < 4000; ++k) {
      const Vec3 d = k == 0 ? Vec3(0, 0, 1) : (k == 1 ? Vec3(0, 0, -1) : random_unit(rng));
      const RayHit want = w.raycast(o, d, 40.0);
      const RayHit got = fan->raycast(w, d, 40.0);
      ASSERT_EQ(got.t, want.t) << k;
      ASSERT_EQ(got.obstacle, want.obstacle) << k;
      canopy += want.obstacle == 0 ? 1 : 0;
    }
  }
  EXPECT_GT(canopy, 200);  // the canopy fills 6.7 % of the sphere of directions from the first origin
  // Straight up from under the canopy: its underside, 6 - 2 - 2 = 2 m above.
  fan->build(w, Vec3(0.3, -0.2, 2.0), 40.0);
  EXPECT_NEAR(fan->raycast(w, Vec3(0, 0, 1), 40.0).t, 2.0, 1e-12);
}

TEST(RayFan, FramesThatDoNotFitFallBackToTheGrid) {
  // More obstacles within reach than the fan holds: not binned, and still the grid's hits.
  World w;
  const int side = 70;  // 4900 > kMaxObstacles
  static_assert(70 * 70 > static_cast<int>(RayFan::kMaxObstacles));
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) w.add(Obstacle::cylinder(-17.5 + 0.5 * i, -17.5 + 0.5 * j, 0.0, 3.0, 0.1));
  w.build_index();
  auto fan = std::make_unique<RayFan>();
  const Vec3 o(0.05, 0.05, 1.0);
  fan->build(w, o, 40.0);
  EXPECT_FALSE(fan->binned());
  SimRng rng(24);
  for (int k = 0; k < 500; ++k) {
    const Vec3 d = random_unit(rng);
    EXPECT_EQ(fan->raycast(w, d, 40.0).t, w.raycast(o, d, 40.0).t);
  }
  // A ray longer than the reach the fan was built for also goes to the grid.
  World small;
  small.add(Obstacle::cylinder(25.0, 0.0, 0.0, 3.0, 0.5));
  small.build_index();
  fan->build(small, o, 10.0);
  ASSERT_TRUE(fan->binned());
  EXPECT_NEAR(fan->raycast(small, Vec3(1, 0, 0), 40.0).t, 25.0 - std::sqrt(0.25 - 0.05 * 0.05) - 0.05, 1e-12);
  // An unindexed world: nothing to bin.
  fan->build(World{}, o, 10.0);
  EXPECT_FALSE(fan->binned());
}

}  // namespace
