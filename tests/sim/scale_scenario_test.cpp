// Scale scenarios (swarm, swap and their forests): start spacing independent of N and equal to the
// crossing's at N = 10, antipodal swarm goals, swap goals a seeded random perfect matching, and
// forests that keep every start and goal clear.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "irbl/models/scale_layout.hpp"
#include "irbl/models/world_generators.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::models;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

World world_of(Scenario s, std::size_t n, std::uint64_t seed, double density = kNaN) {
  GeneratorParams p;
  p.scenario = s;
  p.robots = n;
  p.seed = seed;
  p.density = density;
  p.final_trials = 300;
  return generate_world(p);
}

// Arc length between consecutive starts of a circle layout (the crossing's and the swarm's).
std::vector<double> arc_spacings(const std::vector<RobotTask>& t) {
  std::vector<double> arcs;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Vec3 a = t[i].start, b = t[(i + 1) % t.size()].start;
    const double angle = std::acos(std::clamp(a.head<2>().normalized().dot(b.head<2>().normalized()), -1.0, 1.0));
    arcs.push_back(a.head<2>().norm() * angle);
  }
  return arcs;
}

// Index of the start equal to p (within 1e-9), or -1.
int start_at(const std::vector<RobotTask>& t, const Vec3& p) {
  for (std::size_t k = 0; k < t.size(); ++k)
    if ((t[k].start - p).norm() < 1e-9) return static_cast<int>(k);
  return -1;
}

// The crossing's N = 10 neighbour arc, measured on the world the crossing scenario generates.
double crossing_arc() {
  const World c = world_of(Scenario::kCrossing, 10, 1);
  const std::vector<double> arcs = arc_spacings(c.tasks());
  return arcs.front();
}

TEST(ScaleScenarios, SwarmStartsAreTheCrossingsSpacingApartAndGoalsAntipodal) {
  const double arc10 = crossing_arc();
  EXPECT_NEAR(arc10, 2.0 * std::numbers::pi * 17.0 / 10.0, 1e-9);
  EXPECT_NEAR(kScaleSpacing, arc10, 1e-12);
  for (const std::size_t n : {10u, 20u, 50u, 64u}) {
    const World w = world_of(Scenario::kSwarm, n, 3);
    const auto& t = w.tasks();
    ASSERT_EQ(t.size(), n);
    EXPECT_TRUE(w.obstacles().empty());
    for (const double arc : arc_spacings(t)) EXPECT_NEAR(arc, arc10, 1e-9) << "N " << n;
    const double r = t.front().start.head<2>().norm();
    EXPECT_NEAR(r, static_cast<double>(n) * arc10 / (2.0 * std::numbers::pi), 1e-9);
    for (const RobotTask& k : t) {
      EXPECT_NEAR(k.start.head<2>().norm(), r, 1e-9);
      EXPECT_NEAR((k.goal + k.start).head<2>().norm(), 0.0, 1e-9) << "antipodal";
      EXPECT_EQ(k.goal.z(), k.start.z());
    }
    // The closest pair of starts are neighbours on the circle: chord 2 r sin(pi / N).
    double closest = 1e9;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) closest = std::min(closest, (t[i].start - t[j].start).norm());
    EXPECT_NEAR(closest, 2.0 * r * std::sin(std::numbers::pi / static_cast<double>(n)), 1e-9);
  }
  // At N = 10 the swarm is the crossing.
  const World c = world_of(Scenario::kCrossing, 10, 1), s = world_of(Scenario::kSwarm, 10, 1);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_NEAR((c.tasks()[i].start - s.tasks()[i].start).norm(), 0.0, 1e-9);
}

TEST(ScaleScenarios, SwapStartsAreASquareGridAtTheCrossingsSpacing) {
  const double arc10 = crossing_arc();
  for (const std::size_t n : {10u, 20u, 50u, 64u}) {
    const World w = world_of(Scenario::kSwap, n, 2);
    const auto& t = w.tasks();
    ASSERT_EQ(t.size(), n);
    EXPECT_TRUE(w.obstacles().empty());
    std::size_t columns = 1;  // oracle: the smallest c with c^2 >= N
    while (columns * columns < n) ++columns;
    std::vector<double> xs;
    double closest = 1e9;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::none_of(xs.begin(), xs.end(), [&](double x) { return std::abs(x - t[i].start.x()) < 1e-9; }))
        xs.push_back(t[i].start.x());
      for (std::size_t j = i + 1; j < n; ++j) closest = std::min(closest, (t[i].start - t[j].start).norm());
      // Every start's nearest neighbour is one spacing away (a grid, no isolated robot).
      double nearest = 1e9;
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) nearest = std::min(nearest, (t[i].start - t[j].start).norm());
      EXPECT_NEAR(nearest, arc10, 1e-9) << "N " << n << " robot " << i;
    }
    EXPECT_EQ(xs.size(), columns) << "N " << n;
    EXPECT_NEAR(closest, arc10, 1e-9) << "N " << n;
  }
}

TEST(ScaleScenarios, SwapGoalsAreASeededPerfectMatching) {
  for (const std::size_t n : {2u, 4u, 10u, 20u, 50u, 64u}) {
    for (const std::uint64_t seed : {1u, 2u, 7u}) {
      const World w = world_of(Scenario::kSwap, n, seed);
      const auto& t = w.tasks();
      std::vector<int> partner(n);
      for (std::size_t i = 0; i < n; ++i) {
        partner[i] = start_at(t, t[i].goal);
        ASSERT_GE(partner[i], 0) << "goal of robot " << i << " is a start";
      }
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_NE(partner[i], static_cast<int>(i)) << "no fixed point, N " << n;
        EXPECT_EQ(partner[static_cast<std::size_t>(partner[i])], static_cast<int>(i)) << "involution, N " << n;
      }
      EXPECT_EQ(world_of(Scenario::kSwap, n, seed).to_json(), w.to_json()) << "same seed, same pairing";
    }
    if (n >= 10) {  // 945 or more matchings: two seeds agreeing would be a broken seed
      EXPECT_NE(world_of(Scenario::kSwap, n, 1).to_json(), world_of(Scenario::kSwap, n, 2).to_json());
    }
  }
}

TEST(ScaleScenarios, SwapMatchingIsUniformOverSeeds) {
  // Four robots have exactly three perfect matchings ({01,23}, {02,13}, {03,12}); over 3000 seeds
  // each should come up a third of the time (binomial sd 0.0086: 0.04 is > 4 sd).
  std::map<std::size_t, int> count;
  const int seeds = 3000;
  for (int s = 1; s <= seeds; ++s) {
    const std::vector<std::size_t> p = swap_partners(4, static_cast<std::uint64_t>(s));
    count[p[0]] += 1;  // robot 0's partner names the matching
  }
  ASSERT_EQ(count.size(), 3u);
  for (const auto& [partner, k] : count) {
    EXPECT_NE(partner, 0u);
    EXPECT_NEAR(static_cast<double>(k) / seeds, 1.0 / 3.0, 0.04) << "partner " << partner;
  }
}

TEST(ScaleScenarios, OddSwapLeavesOneRobotToItsMirrorOrInTheCentre) {
  for (const std::size_t n : {1u, 3u, 5u, 7u, 9u, 15u, 25u, 49u}) {
    for (const std::uint64_t seed : {1u, 4u}) {
      const World w = world_of(Scenario::kSwap, n, seed);
      const auto& t = w.tasks();
      std::size_t unpaired = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const int p = start_at(t, t[i].goal);
        if (p >= 0 && p != static_cast<int>(i)) {
          EXPECT_EQ(start_at(t, t[static_cast<std::size_t>(p)].goal), static_cast<int>(i)) << "paired both ways";
          continue;
        }
        ++unpaired;
        // Mirror through the grid centre (the grid is centred on the origin).
        EXPECT_NEAR((t[i].goal + t[i].start).head<2>().norm(), 0.0, 1e-9) << "N " << n;
        const std::size_t c = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n)) - 1e-12));
        const bool full = c * ((n + c - 1) / c) == n;
        if (full) {
          EXPECT_EQ(p, static_cast<int>(i)) << "full grid: the centre robot stays, N " << n;
          EXPECT_NEAR(t[i].start.head<2>().norm(), 0.0, 1e-9);
        } else {
          EXPECT_EQ(p, -1) << "the mirror is an empty cell, N " << n;
        }
      }
      EXPECT_EQ(unpaired, 1u) << "N " << n;
      // Goals are distinct: no two robots head for one point.
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) EXPECT_GT((t[i].goal - t[j].goal).norm(), 1.0);
    }
  }
}

TEST(ScaleScenarios, ForestVariantsKeepStartsAndGoalsClearAndFillTheRegion) {
  // At the forest's density (12 trees per 100 m^2 at its tuned tau for delta = 0.2; no tuning).
  for (const Scenario s : {Scenario::kSwarmForest, Scenario::kSwapForest}) {
    for (const std::size_t n : {10u, 20u, 50u}) {
      GeneratorParams p;
      p.scenario = s;
      p.robots = n;
      p.seed = 5;
      p.density = 12.0;
      p.final_trials = 300;
      const World w = generate_world(p);
      ASSERT_EQ(w.tasks().size(), n);
      // The same layout as the obstacle-free variant.
      const World open = world_of(s == Scenario::kSwarmForest ? Scenario::kSwarm : Scenario::kSwap, n, 5);
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_NEAR((w.tasks()[i].start - open.tasks()[i].start).norm(), 0.0, 1e-12);
        EXPECT_NEAR((w.tasks()[i].goal - open.tasks()[i].goal).norm(), 0.0, 1e-12);
      }
      for (const RobotTask& t : w.tasks()) {
        EXPECT_GE(w.distance(t.start), p.start_clearance + p.delta) << to_string(s) << " N " << n;
        EXPECT_GE(w.distance(t.goal), p.start_clearance + p.delta) << to_string(s) << " N " << n;
      }
      // Trunks (the cylinders) stand in the region the robots cross, and fill it.
      double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
      for (const RobotTask& t : w.tasks())
        for (const Vec3& q : {t.start, t.goal}) {
          lo_x = std::min(lo_x, q.x()), hi_x = std::max(hi_x, q.x());
          lo_y = std::min(lo_y, q.y()), hi_y = std::max(hi_y, q.y());
        }
      const double r = swarm_radius(n);
      std::size_t trunks = 0, inner = 0;
      for (const Obstacle& o : w.obstacles()) {
        if (o.kind != ObstacleKind::kCylinder) continue;
        ++trunks;
        const double x = o.p0.x(), y = o.p0.y();
        if (s == Scenario::kSwarmForest) {
          EXPECT_LE(std::hypot(x, y), r + 1e-9);
          inner += std::hypot(x, y) < 0.5 * r ? 1u : 0u;
        } else {
          const double half = 0.5 * kScaleSpacing;  // each robot's cell
          EXPECT_TRUE(x >= lo_x - half && x <= hi_x + half && y >= lo_y - half && y <= hi_y + half);
          const double width = hi_x - lo_x + kScaleSpacing, height = hi_y - lo_y + kScaleSpacing;
          inner += std::abs(x) < 0.25 * width && std::abs(y) < 0.25 * height ? 1u : 0u;
        }
      }
      const double area = s == Scenario::kSwarmForest ? std::numbers::pi * r * r
                                                      : (hi_x - lo_x + kScaleSpacing) * (hi_y - lo_y + kScaleSpacing);
      EXPECT_NEAR(static_cast<double>(trunks), 0.12 * area, 1.0) << to_string(s) << " N " << n;
      EXPECT_GT(inner, 0u) << "trees in the middle, where the paths cross";
    }
  }
}

TEST(ScaleScenarios, ForestVariantTunesToTheForestsTau) {
  // No density given: the forest's default target tau (8.67 m for delta = 0.2), as Table 4's.
  GeneratorParams p;
  p.scenario = Scenario::kSwarmForest;
  p.robots = 10;
  p.seed = 2;
  GeneratorInfo info;
  const World w = generate_world(p, &info);
  ASSERT_TRUE(info.ok);
  EXPECT_NEAR(w.tau.value, 8.67, 0.1 * 8.67);
  std::printf("swarm-forest N 10: tau %.3f, %zu elements, %.2f per 100 m^2\n", w.tau.value, info.elements,
              info.density);
}

}  // namespace
