// A* against a std::vector Dijkstra on random grids; paths never enter inflated voxels (checked
// against a brute-force inflation from the occupied list); typed budget/no-path/goal statuses;
// replanning triggers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include "irbl/map/altitude_band_map.hpp"
#include "irbl/map/astar_planner.hpp"
#include "irbl/map/global_map.hpp"
#include "irbl/map/path_geometry.hpp"
#include "irbl/map/replanner.hpp"

namespace {

using irbl::StaticVector;
using irbl::Vec3;
using irbl::map::AStarPlanner;
using irbl::map::CellClass;
using irbl::map::GlobalMap;
using irbl::map::GlobalMapConfig;
using irbl::map::MapStatus;
using irbl::map::PlannerConfig;
using irbl::map::PlanStatus;
using irbl::map::VoxelKey;
using irbl::map::VoxelState;

constexpr int kX = 24, kY = 20, kZ = 6;
using Grid = GlobalMap<kX, kY, kZ, 64>;
using Planner = AStarPlanner<20000>;

GlobalMapConfig gcfg(double inflation) {
  GlobalMapConfig c;
  c.origin = Vec3(0.0, 0.0, 0.0);
  c.resolution = 0.2;
  c.inflation_radius = inflation;
  return c;
}

struct RandomWorld {
  std::vector<VoxelKey> occupied;
};

RandomWorld fill_random(Grid& g, std::mt19937& rng, double p_occ, double p_free) {
  RandomWorld w;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int x = 0; x < kX; ++x)
    for (int y = 0; y < kY; ++y)
      for (int z = 0; z < kZ; ++z) {
        const double r = u(rng);
        const VoxelKey k{x, y, z};
        if (r < p_occ) {
          EXPECT_EQ(g.set_state(k, VoxelState::kOccupied), MapStatus::kOk);
          w.occupied.push_back(k);
        } else if (r < p_occ + p_free) {
          EXPECT_EQ(g.set_state(k, VoxelState::kFree), MapStatus::kOk);
        }
      }
  return w;
}

/// No corner cutting, written out: for a move by (dx, dy, dz), each voxel reached by a non-empty
/// subset of its axis steps is enterable.
bool corner_free(const Grid& g, const VoxelKey& k, int dx, int dy, int dz) {
  const int steps[3][3] = {{dx, 0, 0}, {0, dy, 0}, {0, 0, dz}};
  for (int mask = 1; mask < 8; ++mask) {
    VoxelKey q = k;
    for (int a = 0; a < 3; ++a) {
      if ((mask >> a & 1) == 0) continue;
      q.x += steps[a][0];
      q.y += steps[a][1];
      q.z += steps[a][2];
    }
    if (q == k) continue;  // an axis with no step: the start voxel (exempt)
    const CellClass c = g.classify(q);
    if (c == CellClass::kOutside || c == CellClass::kBlocked) return false;
  }
  return true;
}

/// Dijkstra over the same move model (26-neighbour, length * factor for unknown targets, blocked
/// and outside never entered, no corner cutting, start exempt). A move down (up) one voxel costs
/// `descent_extra` (`ascent_extra`) voxels on top of its length. Returns the cost to `goal` (inf if
/// unreachable).
double dijkstra(const Grid& g, const VoxelKey& s, const VoxelKey& t, double unknown_factor, double descent_extra = 0.0,
                double ascent_extra = 0.0) {
  const auto idx = [](const VoxelKey& k) { return static_cast<std::size_t>(k.x + kX * (k.y + kY * k.z)); };
  std::vector<double> dist(static_cast<std::size_t>(kX * kY * kZ), INFINITY);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  dist[idx(s)] = 0.0;
  pq.push({0.0, idx(s)});
  while (!pq.empty()) {
    const auto [d, i] = pq.top();
    pq.pop();
    if (d > dist[i]) continue;
    const VoxelKey k{static_cast<int>(i % kX), static_cast<int>((i / kX) % kY), static_cast<int>(i / (kX * kY))};
    if (k == t) return d;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const VoxelKey n{k.x + dx, k.y + dy, k.z + dz};
          const CellClass c = g.classify(n);
          if (c == CellClass::kOutside || c == CellClass::kBlocked) continue;
          if (!corner_free(g, k, dx, dy, dz)) continue;
          const double vertical = dz < 0 ? descent_extra : (dz > 0 ? ascent_extra : 0.0);
          const double step = 0.2 * (std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)) + vertical) *
                              (c == CellClass::kUnknown ? unknown_factor : 1.0);
          if (d + step < dist[idx(n)]) {
            dist[idx(n)] = d + step;
            pq.push({d + step, idx(n)});
          }
        }
  }
  return INFINITY;
}

Vec3 centre(const VoxelKey& k) { return Vec3((k.x + 0.5) * 0.2, (k.y + 0.5) * 0.2, (k.z + 0.5) * 0.2); }

/// Every voxel observed free, then a wall across the map (all y) at x voxel `wall_x`, z voxels 0..wall_top.
void free_with_wall(Grid& g, int wall_x, int wall_top) {
  for (int x = 0; x < kX; ++x)
    for (int y = 0; y < kY; ++y)
      for (int z = 0; z < kZ; ++z) ASSERT_EQ(g.set_state(VoxelKey{x, y, z}, VoxelState::kFree), MapStatus::kOk);
  for (int y = 0; y < kY; ++y)
    for (int z = 0; z <= wall_top; ++z) ASSERT_EQ(g.set_state(VoxelKey{wall_x, y, z}, VoxelState::kOccupied), MapStatus::kOk);
}

/// Brute-force inflation: voxel v is blocked when some occupied voxel's centre is within r_inf.
std::vector<bool> brute_inflation(const RandomWorld& w, double r_inf) {
  std::vector<bool> blocked(static_cast<std::size_t>(kX * kY * kZ), false);
  for (int x = 0; x < kX; ++x)
    for (int y = 0; y < kY; ++y)
      for (int z = 0; z < kZ; ++z)
        for (const VoxelKey& o : w.occupied) {
          const double dx = 0.2 * (o.x - x), dy = 0.2 * (o.y - y), dz = 0.2 * (o.z - z);
          if (std::sqrt(dx * dx + dy * dy + dz * dz) <= r_inf + 1e-9)
            blocked[static_cast<std::size_t>(x + kX * (y + kY * z))] = true;
        }
  return blocked;
}

bool brute_blocked(const std::vector<bool>& inflated, const Vec3& p) {
  const int x = static_cast<int>(std::floor(p.x() / 0.2)), y = static_cast<int>(std::floor(p.y() / 0.2)),
            z = static_cast<int>(std::floor(p.z() / 0.2));
  if (x < 0 || y < 0 || z < 0 || x >= kX || y >= kY || z >= kZ) return true;
  return inflated[static_cast<std::size_t>(x + kX * (y + kY * z))];
}

/// A random start voxel and a random goal voxel that is not blocked (redrawn until it is not).
std::pair<VoxelKey, VoxelKey> random_start_and_goal(const Grid& g, std::mt19937& rng) {
  std::uniform_int_distribution<int> ux(0, kX - 1), uy(0, kY - 1), uz(0, kZ - 1);
  const VoxelKey s{ux(rng), uy(rng), uz(rng)};
  VoxelKey t{ux(rng), uy(rng), uz(rng)};
  while (g.classify(t) == CellClass::kBlocked) t = VoxelKey{ux(rng), uy(rng), uz(rng)};
  return {s, t};
}

TEST(AStar, CostEqualsDijkstraOnRandomGrids) {
  std::mt19937 rng(21);
  auto planner = std::make_unique<Planner>();
  int reached = 0, unreachable = 0;
  for (int trial = 0; trial < 40; ++trial) {
    auto g = std::make_unique<Grid>(gcfg(trial % 2 == 0 ? 0.0 : 0.2));
    const double p_occ = trial % 4 == 2 ? 0.9 : (trial % 2 == 0 ? 0.3 : 0.08);
    const RandomWorld w = fill_random(*g, rng, p_occ, 0.2);
    const auto [s, t] = random_start_and_goal(*g, rng);
    PlannerConfig pc;
    pc.unknown_cost_factor = 1.0 + 0.25 * (trial % 5);
    pc.heuristic_weight = 1.0;  // exact A*
    pc.shorten = false;
    StaticVector<Vec3, 1024> path;
    const auto r = planner->plan(centre(s), centre(t), *g, pc, path);
    const double want = dijkstra(*g, s, t, pc.unknown_cost_factor);
    if (std::isinf(want)) {
      ++unreachable;
      EXPECT_EQ(r.status, PlanStatus::kNoPath) << trial;
      EXPECT_FALSE(r.reached_goal);
      EXPECT_GE(path.size(), 1u);  // best partial path (at least the start)
    } else {
      ++reached;
      ASSERT_EQ(r.status, PlanStatus::kOk) << trial;
      EXPECT_NEAR(r.cost, want, 1e-9) << trial;
      // The unshortened chain re-costed independently gives the same cost.
      double c = 0.0;
      for (std::size_t i = 1; i + 1 < path.size(); ++i) {
        const VoxelKey k{static_cast<int>(std::floor(path[i].x() / 0.2)), static_cast<int>(std::floor(path[i].y() / 0.2)),
                         static_cast<int>(std::floor(path[i].z() / 0.2))};
        const double len = (path[i] - (i == 1 ? centre(s) : path[i - 1])).norm();
        c += len * (g->classify(k) == CellClass::kUnknown ? pc.unknown_cost_factor : 1.0);
      }
      EXPECT_NEAR(c, want, 1e-9) << trial;
      // Weighted A* (the default weight): reaches the goal within weight x optimal.
      PlannerConfig pw = pc;
      pw.heuristic_weight = 1.2;
      const auto rw = planner->plan(centre(s), centre(t), *g, pw, path);
      ASSERT_EQ(rw.status, PlanStatus::kOk);
      EXPECT_GE(rw.cost, want - 1e-9);
      EXPECT_LE(rw.cost, 1.2 * want + 1e-9);
    }
  }
  EXPECT_GT(reached, 15);
  EXPECT_GT(unreachable, 0);
}

// The band-edge prices of vertical moves (PlannerConfig::descent_cost_factor, ascent_cost_factor):
// exact A* matches Dijkstra over the same priced move model, weighted A* stays within its weight,
// and on an open grid a drop of dz costs descent_cost_factor * dz (analytic).
TEST(AStar, VerticalMovePricesEqualDijkstra) {
  std::mt19937 rng(77);
  auto planner = std::make_unique<Planner>();
  int reached = 0;
  for (int trial = 0; trial < 30; ++trial) {
    auto g = std::make_unique<Grid>(gcfg(0.0));
    fill_random(*g, rng, trial % 3 == 0 ? 0.25 : 0.1, 0.3);
    const auto [s, t] = random_start_and_goal(*g, rng);
    PlannerConfig pc;
    pc.unknown_cost_factor = 1.0 + 0.5 * (trial % 3);
    pc.descent_cost_factor = 1.0 + 3.7 * (trial % 4);  // up to 12.1 (the upright -7 deg edge: 8.14)
    pc.ascent_cost_factor = 1.0 + 0.6 * (trial % 3);
    pc.heuristic_weight = 1.0;
    pc.shorten = false;
    StaticVector<Vec3, 1024> path;
    const auto r = planner->plan(centre(s), centre(t), *g, pc, path);
    const double want =
        dijkstra(*g, s, t, pc.unknown_cost_factor, pc.descent_cost_factor - 1.0, pc.ascent_cost_factor - 1.0);
    if (std::isinf(want)) {
      EXPECT_EQ(r.status, PlanStatus::kNoPath) << trial;
      continue;
    }
    ++reached;
    ASSERT_EQ(r.status, PlanStatus::kOk) << trial;
    EXPECT_NEAR(r.cost, want, 1e-9) << trial;
    PlannerConfig pw = pc;
    pw.heuristic_weight = 1.2;
    const auto rw = planner->plan(centre(s), centre(t), *g, pw, path);
    ASSERT_EQ(rw.status, PlanStatus::kOk) << trial;
    EXPECT_GE(rw.cost, want - 1e-9) << trial;
    EXPECT_LE(rw.cost, 1.2 * want + 1e-9) << trial;
  }
  EXPECT_GT(reached, 15);

  // Open, all-free grid: a straight drop of 4 voxels costs 4 * 0.2 * factor, a climb 4 * 0.2 * factor_up.
  auto open = std::make_unique<Grid>(gcfg(0.0));
  for (int x = 0; x < kX; ++x)
    for (int y = 0; y < kY; ++y)
      for (int z = 0; z < kZ; ++z) ASSERT_EQ(open->set_state(VoxelKey{x, y, z}, VoxelState::kFree), MapStatus::kOk);
  PlannerConfig pc;
  pc.heuristic_weight = 1.0;
  pc.shorten = false;
  pc.descent_cost_factor = 8.14;
  pc.ascent_cost_factor = 1.5;
  StaticVector<Vec3, 1024> path;
  const auto down = planner->plan(centre(VoxelKey{5, 5, 5}), centre(VoxelKey{5, 5, 1}), *open, pc, path);
  ASSERT_EQ(down.status, PlanStatus::kOk);
  EXPECT_NEAR(down.cost, 4 * 0.2 * 8.14, 1e-9);
  const auto up = planner->plan(centre(VoxelKey{5, 5, 1}), centre(VoxelKey{5, 5, 5}), *open, pc, path);
  ASSERT_EQ(up.status, PlanStatus::kOk);
  EXPECT_NEAR(up.cost, 4 * 0.2 * 1.5, 1e-9);
  // Invalid prices are refused (typed), not silently used.
  pc.descent_cost_factor = 0.5;
  EXPECT_EQ(planner->plan(centre(VoxelKey{5, 5, 5}), centre(VoxelKey{5, 5, 1}), *open, pc, path).status,
            PlanStatus::kBadInput);
  pc.descent_cost_factor = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(planner->plan(centre(VoxelKey{5, 5, 5}), centre(VoxelKey{5, 5, 1}), *open, pc, path).status,
            PlanStatus::kBadInput);
}

TEST(AStar, SearchTableChunksAreInitialisedOnFirstProbe) {
  // A planner whose table is initialised chunk by chunk on first probe plans exactly as one whose
  // whole table was written at init (commit_table), and touches only the chunks it probed.
  std::mt19937 rng(33);
  auto lazy = std::make_unique<Planner>();
  auto committed = std::make_unique<Planner>();
  EXPECT_EQ(lazy->chunks_ready(), 0u);
  committed->commit_table();
  EXPECT_EQ(committed->chunks_ready(), Planner::table_chunks());
  std::size_t after_first = 0;
  for (int trial = 0; trial < 30; ++trial) {
    auto g = std::make_unique<Grid>(gcfg(trial % 2 == 0 ? 0.0 : 0.2));
    (void)fill_random(*g, rng, trial % 3 == 0 ? 0.3 : 0.08, 0.2);
    std::uniform_int_distribution<int> ux(0, kX - 1), uy(0, kY - 1), uz(0, kZ - 1);
    const VoxelKey s{ux(rng), uy(rng), uz(rng)};
    const VoxelKey t{ux(rng), uy(rng), uz(rng)};
    PlannerConfig pc;
    pc.shorten = trial % 2 == 0;
    StaticVector<Vec3, 1024> pa, pb;
    const auto ra = lazy->plan(centre(s), centre(t), *g, pc, pa);
    const auto rb = committed->plan(centre(s), centre(t), *g, pc, pb);
    ASSERT_EQ(ra.status, rb.status) << trial;
    ASSERT_EQ(ra.expansions, rb.expansions) << trial;
    ASSERT_EQ(ra.cost, rb.cost) << trial;
    ASSERT_EQ(pa.size(), pb.size()) << trial;
    for (std::size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]) << trial << " point " << i;
    if (trial == 0) after_first = lazy->chunks_ready();
  }
  // A 24 x 20 x 6 grid has 2,880 voxels: its searches probe a small part of the 65,536-slot table.
  EXPECT_GT(after_first, 0u);
  EXPECT_GE(lazy->chunks_ready(), after_first);
  EXPECT_LT(lazy->chunks_ready(), Planner::table_chunks());
  lazy->commit_table();
  EXPECT_EQ(lazy->chunks_ready(), Planner::table_chunks());
}

TEST(AStar, PathsNeverEnterInflatedVoxels) {
  std::mt19937 rng(8);
  auto planner = std::make_unique<Planner>();
  const double r_inf = 0.3;
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    auto g = std::make_unique<Grid>(gcfg(r_inf));
    const RandomWorld w = fill_random(*g, rng, 0.025, 0.5);
    const std::vector<bool> inflated = brute_inflation(w, r_inf);
    const Vec3 s(0.3, 0.3 + 0.1 * (trial % 10), 0.5);
    const Vec3 t(4.5, 3.5 - 0.1 * (trial % 7), 0.7);
    if (brute_blocked(inflated, t)) continue;
    for (const bool shorten : {false, true}) {
      PlannerConfig pc;
      pc.shorten = shorten;
      StaticVector<Vec3, 1024> path;
      const auto r = planner->plan(s, t, *g, pc, path);
      if (r.status != PlanStatus::kOk) continue;
      ++checked;
      // Every sample of every segment (the start's own voxel exempt) is outside the inflation.
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        for (int k = 0; k <= 99; ++k) {
          const Vec3 p = path[i] + (path[i + 1] - path[i]) * (static_cast<double>(k) / 99.0);
          if (i == 0 && (p - s).cwiseAbs().maxCoeff() < 1e-12) continue;
          const bool in_start_voxel = std::floor(p.x() / 0.2) == std::floor(s.x() / 0.2) &&
                                      std::floor(p.y() / 0.2) == std::floor(s.y() / 0.2) &&
                                      std::floor(p.z() / 0.2) == std::floor(s.z() / 0.2);
          if (in_start_voxel) continue;
          ASSERT_FALSE(brute_blocked(inflated, p)) << "trial " << trial << " seg " << i << " shorten " << shorten;
        }
      }
      if (shorten) {
        EXPECT_LE(path.size(), r.chain_voxels + 1);
      }
    }
  }
  EXPECT_GT(checked, 10);
}

TEST(AStar, BudgetExhaustionAndOtherFailuresAreTyped) {
  auto planner = std::make_unique<Planner>();
  auto g = std::make_unique<Grid>(gcfg(0.0));
  StaticVector<Vec3, 1024> path;
  PlannerConfig pc;
  pc.max_expansions = 10;
  pc.unknown_cost_factor = 2.0;
  auto r = planner->plan(Vec3(0.1, 0.1, 0.1), Vec3(4.7, 3.9, 1.1), *g, pc, path);
  EXPECT_EQ(r.status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(r.expansions, 10u);
  ASSERT_GE(path.size(), 2u);  // partial path toward the goal
  EXPECT_LT((path.back() - Vec3(4.7, 3.9, 1.1)).norm(), (Vec3(0.1, 0.1, 0.1) - Vec3(4.7, 3.9, 1.1)).norm());

  // A node pool smaller than the search is also a budget exhaustion, not a crash.
  auto tiny = std::make_unique<AStarPlanner<50>>();
  pc.max_expansions = 1000000;
  r = tiny->plan(Vec3(0.1, 0.1, 0.1), Vec3(4.7, 3.9, 1.1), *g, pc, path);
  EXPECT_EQ(r.status, PlanStatus::kBudgetExhausted);

  pc = PlannerConfig{};
  EXPECT_EQ(planner->plan(Vec3(-1, 0, 0), Vec3(1, 1, 1), *g, pc, path).status, PlanStatus::kStartOutsideMap);
  EXPECT_EQ(path.size(), 0u);
  EXPECT_EQ(planner->plan(Vec3(1, 1, 1), Vec3(10, 1, 1), *g, pc, path).status, PlanStatus::kGoalOutsideMap);
  EXPECT_EQ(planner->plan(Vec3(std::nan(""), 1, 1), Vec3(1, 1, 1), *g, pc, path).status, PlanStatus::kBadInput);
  // A wall (all z, all y) at x = 2.0 m: no path, search complete.
  for (int y = 0; y < kY; ++y)
    for (int z = 0; z < kZ; ++z) ASSERT_EQ(g->set_state(VoxelKey{10, y, z}, VoxelState::kOccupied), MapStatus::kOk);
  r = planner->plan(Vec3(0.5, 0.5, 0.5), Vec3(4.0, 2.0, 0.5), *g, pc, path);
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_NEAR(path.back().x(), 1.9, 1e-9);  // the partial path ends against the wall
  r = planner->plan(Vec3(0.5, 0.5, 0.5), Vec3(2.01, 2.0, 0.5), *g, pc, path);
  EXPECT_EQ(r.status, PlanStatus::kGoalBlocked);
}

TEST(Replanner, ReplansOnPeriodGoalMoveAndBlockage) {
  auto g = std::make_unique<Grid>(gcfg(0.2));
  for (int x = 0; x < kX; ++x)
    for (int y = 0; y < kY; ++y)
      for (int z = 0; z < kZ; ++z) ASSERT_EQ(g->set_state(VoxelKey{x, y, z}, VoxelState::kFree), MapStatus::kOk);
  irbl::map::ReplanConfig rc;
  rc.period_s = 1.0;
  auto rp = std::make_unique<irbl::map::Replanner<20000, 256>>(rc);
  const Vec3 goal(4.5, 2.1, 0.5);
  auto o = rp->update(0.0, Vec3(0.3, 2.1, 0.5), goal, *g);
  EXPECT_TRUE(o.replanned);
  EXPECT_EQ(o.reason, irbl::map::ReplanReason::kFirst);
  EXPECT_EQ(o.result.status, PlanStatus::kOk);
  EXPECT_EQ(rp->path().size(), 3u);  // start, goal-voxel centre, goal: straight line of sight
  o = rp->update(0.5, Vec3(0.5, 2.1, 0.5), goal, *g);
  EXPECT_FALSE(o.replanned);
  // An obstacle appears on the path: replanned at once, around it.
  ASSERT_EQ(g->set_state(VoxelKey{12, 10, 2}, VoxelState::kOccupied), MapStatus::kOk);
  EXPECT_TRUE(rp->path_blocked(Vec3(0.5, 2.1, 0.5), *g));
  o = rp->update(0.6, Vec3(0.5, 2.1, 0.5), goal, *g);
  EXPECT_TRUE(o.replanned);
  EXPECT_EQ(o.reason, irbl::map::ReplanReason::kBlocked);
  EXPECT_FALSE(rp->path_blocked(Vec3(0.5, 2.1, 0.5), *g));
  EXPECT_GT(rp->path().size(), 3u);
  o = rp->update(1.7, Vec3(0.6, 2.1, 0.5), goal, *g);
  EXPECT_EQ(o.reason, irbl::map::ReplanReason::kPeriod);
  o = rp->update(1.8, Vec3(0.6, 2.1, 0.5), goal + Vec3(0.0, 1.0, 0.0), *g);
  EXPECT_EQ(o.reason, irbl::map::ReplanReason::kGoalMoved);
}

TEST(Replanner, AFreshPathIsNeverReadAsBlocked) {
  // Random cluttered maps, the robot's start inside an inflated zone or not: the path A* returns
  // must pass the replanner's own blocked check on the same map (no corner cutting).
  std::mt19937 rng(21);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    auto g = std::make_unique<Grid>(gcfg(0.3));
    (void)fill_random(*g, rng, 0.03, 0.6);
    auto rp = std::make_unique<irbl::map::Replanner<20000, 256>>(irbl::map::ReplanConfig{});
    const Vec3 s(0.3, 0.3 + 0.1 * (trial % 10), 0.5);
    const Vec3 t(4.5, 3.5 - 0.1 * (trial % 7), 0.7);
    const auto o = rp->update(0.0, s, t, *g);
    if (o.result.status != PlanStatus::kOk) continue;
    ++checked;
    EXPECT_FALSE(rp->path_blocked(s, *g)) << "trial " << trial;
  }
  EXPECT_GT(checked, 20);
}

TEST(Replanner, PeriodicReplanKeepsThePathUnlessClearlyShorter) {
  // Free map with a pillar (all z) between start and goal: two mirror routes around it.
  auto g = std::make_unique<Grid>(gcfg(0.2));
  for (int x = 0; x < kX; ++x)
    for (int y = 0; y < kY; ++y)
      for (int z = 0; z < kZ; ++z) ASSERT_EQ(g->set_state(VoxelKey{x, y, z}, VoxelState::kFree), MapStatus::kOk);
  for (int y = 8; y <= 11; ++y)
    for (int z = 0; z < kZ; ++z) ASSERT_EQ(g->set_state(VoxelKey{12, y, z}, VoxelState::kOccupied), MapStatus::kOk);
  irbl::map::ReplanConfig rc;
  rc.period_s = 1.0;
  rc.switch_gain = 0.15;
  auto rp = std::make_unique<irbl::map::Replanner<20000, 256>>(rc);
  const Vec3 goal(4.5, 2.0, 0.5);
  ASSERT_EQ(rp->update(0.0, Vec3(0.3, 2.0, 0.5), goal, *g).result.status, PlanStatus::kOk);
  const double side = rp->path()[1].y() - 2.0;  // which way around the pillar
  ASSERT_GT(std::abs(side), 0.3);
  const std::vector<Vec3> first(rp->path().begin(), rp->path().end());
  // The robot drifts 0.1 m toward the other side: the other route becomes slightly shorter, which
  // alone would flip the plan; the hysteresis keeps the first.
  const Vec3 drifted(0.4, 2.0 - std::copysign(0.1, side), 0.5);
  auto o = rp->update(1.1, drifted, goal, *g);
  EXPECT_TRUE(o.replanned);
  EXPECT_EQ(o.reason, irbl::map::ReplanReason::kPeriod);
  EXPECT_TRUE(o.kept_previous);
  ASSERT_EQ(rp->path().size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(rp->path()[i], first[i]);
  // Far on the other side (the first route's remainder is now much longer): it switches.
  const Vec3 across(1.6, 2.0 - std::copysign(1.0, side), 0.5);
  o = rp->update(2.2, across, goal, *g);
  EXPECT_FALSE(o.kept_previous);
  EXPECT_LT((rp->path()[1].y() - 2.0) * side, 0.0);
  // switch_gain = 0: every periodic replan takes the new path (the plain replanner).
  rc.switch_gain = 0.0;
  auto plain = std::make_unique<irbl::map::Replanner<20000, 256>>(rc);
  (void)plain->update(0.0, Vec3(0.3, 2.0, 0.5), goal, *g);
  EXPECT_FALSE(plain->update(1.1, drifted, goal, *g).kept_previous);
}

TEST(Replanner, HysteresisComparesPricedLengths) {
  // A wall across the map (x voxel 10, z voxels 0-3) leaves only a gap over it: the first path
  // climbs 0.6 m. Then a gap opens at the wall's side (y voxel 0): around it is longer than over it
  // (so a plain-length hysteresis would keep the climb) but with climbing priced 20x it is much
  // cheaper, and the periodic replan takes it.
  auto g = std::make_unique<Grid>(gcfg(0.0));
  free_with_wall(*g, 10, 3);
  irbl::map::ReplanConfig rc;
  rc.period_s = 1.0;
  rc.switch_gain = 0.15;
  rc.planner.ascent_cost_factor = 20.0;
  auto rp = std::make_unique<irbl::map::Replanner<20000, 256>>(rc);
  const Vec3 start(0.3, 2.0, 0.3), goal(4.5, 2.0, 0.3);
  ASSERT_EQ(rp->update(0.0, start, goal, *g).result.status, PlanStatus::kOk);
  const std::vector<Vec3> over(rp->path().begin(), rp->path().end());
  double top = 0.0;
  for (const Vec3& v : over) top = std::max(top, v.z());
  ASSERT_GT(top, 0.8);  // over the wall (z voxel 4 and up)
  for (int z = 0; z <= 3; ++z) ASSERT_EQ(g->set_state(VoxelKey{10, 0, z}, VoxelState::kFree), MapStatus::kOk);
  const auto o = rp->update(1.1, start, goal, *g);
  ASSERT_TRUE(o.replanned);
  EXPECT_EQ(o.reason, irbl::map::ReplanReason::kPeriod);
  EXPECT_FALSE(o.kept_previous);
  const std::span<const Vec3> around = rp->path().span();
  for (const Vec3& v : around) EXPECT_LT(v.z(), 0.45);  // level: no climb
  // The premise, computed here: longer than (1 - gain) x over by plain length, cheaper priced.
  const double over_len = irbl::map::path_length(over), around_len = irbl::map::path_length(around);
  EXPECT_GT(around_len, (1.0 - rc.switch_gain) * over_len);
  EXPECT_LT(irbl::map::priced_path_length(around, 1.0, 20.0),
            (1.0 - rc.switch_gain) * irbl::map::priced_path_length(over, 1.0, 20.0));
  // priced_length on its own (analytic): 3-4-5 segment dropping 4, rising 4.
  EXPECT_DOUBLE_EQ(irbl::map::priced_length(Vec3(0, 0, 4), Vec3(3, 0, 0), 8.0, 2.0), 5.0 + 7.0 * 4.0);
  EXPECT_DOUBLE_EQ(irbl::map::priced_length(Vec3(0, 0, 0), Vec3(3, 0, 4), 8.0, 2.0), 5.0 + 1.0 * 4.0);
  EXPECT_DOUBLE_EQ(irbl::map::priced_length(Vec3(0, 0, 0), Vec3(3, 4, 0), 8.0, 2.0), 5.0);
}

TEST(Replanner, StartInsideInflationMayLeaveButNotRunIntoTheObstacle) {
  auto g = std::make_unique<Grid>(gcfg(0.5));
  for (int x = 0; x < kX; ++x)
    for (int y = 0; y < kY; ++y)
      for (int z = 0; z < kZ; ++z) ASSERT_EQ(g->set_state(VoxelKey{x, y, z}, VoxelState::kFree), MapStatus::kOk);
  ASSERT_EQ(g->set_state(VoxelKey{10, 10, 2}, VoxelState::kOccupied), MapStatus::kOk);  // centre (2.1, 2.1, 0.5)
  const Vec3 a(2.1, 2.25, 0.5);  // 0.15 m from its centre: deep inside the 0.5 m inflation
  // Leaving straight away (+y): the blocked run (its own voxel and the next) is exempt.
  EXPECT_TRUE(irbl::map::segment_free_leaving(*g, a, Vec3(2.1, 3.5, 0.5), 0.5));
  EXPECT_FALSE(irbl::map::segment_free(*g, a, Vec3(2.1, 3.5, 0.5), true));  // only its own voxel
  // Through the occupied voxel (-y): blocked (the run is longer than the exempt length).
  EXPECT_FALSE(irbl::map::segment_free_leaving(*g, a, Vec3(2.1, 0.9, 0.5), 0.5));
  // Leaving, then entering another inflated zone: blocked.
  ASSERT_EQ(g->set_state(VoxelKey{10, 17, 2}, VoxelState::kOccupied), MapStatus::kOk);  // y 3.5
  EXPECT_FALSE(irbl::map::segment_free_leaving(*g, a, Vec3(2.1, 3.9, 0.5), 0.5));
}

TEST(AltitudeBand, PathsStayInsideTheBand) {
  // A wall across the map up to z = 0.8 m: without the band, A* goes over it at z >= 0.9 m;
  // with a 0-0.8 m band the wall cannot be passed (no path), and a gap below the band's ceiling
  // is found instead when there is one.
  auto g = std::make_unique<Grid>(gcfg(0.0));
  free_with_wall(*g, 12, 3);
  auto planner = std::make_unique<Planner>();
  StaticVector<Vec3, 1024> path;
  const Vec3 s(0.5, 2.0, 0.3), t(4.5, 2.0, 0.3);
  auto r = planner->plan(s, t, *g, PlannerConfig{}, path);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  double top = 0.0;
  for (const Vec3& v : path) top = std::max(top, v.z());
  EXPECT_GT(top, 0.8);  // over the wall
  const irbl::map::AltitudeBandMap<Grid> band(*g, 0.0, 0.8, s, t);
  r = planner->plan(s, t, band, PlannerConfig{}, path);
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  for (const Vec3& v : path) EXPECT_LE(v.z(), 0.8);
  // A gap in the wall at y = 3.0-3.2 m, z 0.2-0.4 m.
  ASSERT_EQ(g->set_state(VoxelKey{12, 15, 1}, VoxelState::kFree), MapStatus::kOk);
  r = planner->plan(s, t, band, PlannerConfig{}, path);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    for (int k = 0; k <= 50; ++k) {
      const Vec3 p = path[i] + (path[i + 1] - path[i]) * (k / 50.0);
      EXPECT_LE(p.z(), 0.8 + 1e-9);
    }
  }
  // A start below the band's floor still plans (its own layer is let in).
  const irbl::map::AltitudeBandMap<Grid> high(*g, 0.5, 1.1, s, t);
  r = planner->plan(s, t, high, PlannerConfig{}, path);
  EXPECT_EQ(r.status, PlanStatus::kOk);
  // An empty band (z_min > z_max) is no band.
  const irbl::map::AltitudeBandMap<Grid> none(*g, 1.0, 0.0, s, t);
  EXPECT_EQ(none.classify(VoxelKey{3, 3, 5}), g->classify(VoxelKey{3, 3, 5}));
}

}  // namespace
