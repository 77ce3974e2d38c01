// GlobalMap: inflation counts vs a brute-force distance check, accumulation from the local map vs
// a brute-force downsampling, block pool exhaustion.
#include "irbl/map/global_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <random>
#include <vector>

#include "irbl/map/local_map.hpp"

namespace {

using irbl::Vec3;
using irbl::map::CellClass;
using irbl::map::GlobalMap;
using irbl::map::GlobalMapConfig;
using irbl::map::LocalMap;
using irbl::map::LocalMapConfig;
using irbl::map::MapStatus;
using irbl::map::VoxelKey;
using irbl::map::VoxelState;

using SmallGlobal = GlobalMap<40, 36, 12, 64>;

GlobalMapConfig gcfg(double inflation) {
  GlobalMapConfig c;
  c.origin = Vec3(-4.0, -3.6, -1.2);
  c.resolution = 0.2;
  c.inflation_radius = inflation;
  return c;
}

// Returns the largest inflation count seen.
int check_inflation_under_random_edits(double inflation, int edits) {
  auto g = std::make_unique<SmallGlobal>(gcfg(inflation));
  EXPECT_EQ(g->status(), MapStatus::kOk);
  const VoxelKey k0 = g->min_key();
  EXPECT_EQ(k0.x, -20);
  EXPECT_EQ(k0.z, -6);
  std::mt19937 rng(1);
  std::vector<VoxelKey> keys;
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 36; ++y)
      for (int z = 0; z < 12; ++z) keys.push_back(VoxelKey{k0.x + x, k0.y + y, k0.z + z});
  std::vector<VoxelState> truth(keys.size(), VoxelState::kUnknown);
  for (int it = 0; it < edits; ++it) {
    const std::size_t i = rng() % keys.size();
    const auto s = static_cast<VoxelState>(rng() % 3);
    EXPECT_EQ(g->set_state(keys[i], s), MapStatus::kOk);
    truth[i] = s;
  }
  std::vector<VoxelKey> occ;
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (truth[i] == VoxelState::kOccupied) occ.push_back(keys[i]);
  EXPECT_GT(occ.size(), 100u);
  const double r = inflation / 0.2;
  int largest = 0;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    int count = 0;
    for (const VoxelKey& o : occ) {
      const double dx = o.x - keys[i].x, dy = o.y - keys[i].y, dz = o.z - keys[i].z;
      if (dx * dx + dy * dy + dz * dz <= r * r + 1e-9) ++count;
    }
    largest = std::max(largest, count);
    EXPECT_EQ(g->state(keys[i]), truth[i]);
    EXPECT_EQ(static_cast<int>(g->inflation_count(keys[i])), count) << i;
    const CellClass want =
        count > 0 ? CellClass::kBlocked : (truth[i] == VoxelState::kFree ? CellClass::kFree : CellClass::kUnknown);
    EXPECT_EQ(g->classify(keys[i]), want);
    if (::testing::Test::HasFailure()) return largest;
  }
  EXPECT_EQ(g->classify(VoxelKey{k0.x - 1, k0.y, k0.z}), CellClass::kOutside);
  EXPECT_TRUE(g->blocked_at(Vec3(100.0, 0.0, 0.0)));
  EXPECT_TRUE(g->blocked_at(Vec3(std::nan(""), 0.0, 0.0)));
  return largest;
}

TEST(GlobalMap, InflationMatchesBruteForceUnderRandomEdits) { check_inflation_under_random_edits(0.45, 4000); }

TEST(GlobalMap, WideInflationCountsBeyondEightBits) {
  // 1.4 m (7 voxels, 1419 offsets): the planner's inflation at delta = 1 m. A voxel then has more
  // than 255 occupied voxels within the radius (here about a quarter of all voxels are occupied),
  // which an 8-bit count could not hold.
  EXPECT_GT(check_inflation_under_random_edits(1.4, 30000), 255);
}

// The 3.2 x 3.2 x 1.6 m local map at 0.1 m (3 m beams) the fold tests feed the global map with.
std::unique_ptr<LocalMap<32, 32, 16>> small_local() {
  LocalMapConfig lc;
  lc.resolution = 0.1;
  lc.max_range = 3.0;
  return std::make_unique<LocalMap<32, 32, 16>>(lc);
}

TEST(GlobalMap, AccumulatesTheLocalMapByDownsampling) {
  auto local = small_local();
  auto g = std::make_unique<SmallGlobal>(gcfg(0.0));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < 6; ++s) {
    const Vec3 robot(0.25 * s - 0.6, 0.1 * s, 0.05 * s);
    ASSERT_EQ(local->recenter(robot), MapStatus::kOk);
    std::vector<Vec3> pts;
    for (int i = 0; i < 400; ++i) pts.push_back(robot + 2.0 * Vec3(u(rng), u(rng), 0.4 * u(rng)));
    ASSERT_EQ(local->insert_scan(robot, pts).status, MapStatus::kOk);
    // Expected, from the previous global state and the local window, voxel by voxel.
    std::vector<std::pair<VoxelKey, VoxelState>> expect;
    const VoxelKey w = local->window_min();
    const VoxelKey k0 = g->min_key();
    for (int x = 0; x < 40; ++x)
      for (int y = 0; y < 36; ++y)
        for (int z = 0; z < 12; ++z) {
          const VoxelKey gk{k0.x + x, k0.y + y, k0.z + z};
          bool occ = false, fr = false;
          for (int c = 0; c < 8; ++c) {
            const VoxelKey lk{2 * gk.x + (c & 1), 2 * gk.y + ((c >> 1) & 1), 2 * gk.z + ((c >> 2) & 1)};
            if (lk.x < w.x || lk.x >= w.x + 32 || lk.y < w.y || lk.y >= w.y + 32 || lk.z < w.z || lk.z >= w.z + 16)
              continue;
            const VoxelState ls = local->state(lk);
            occ = occ || ls == VoxelState::kOccupied;
            fr = fr || ls == VoxelState::kFree;
          }
          expect.emplace_back(gk, occ ? VoxelState::kOccupied : (fr ? VoxelState::kFree : g->state(gk)));
        }
    const auto st = g->accumulate(*local);
    ASSERT_EQ(st.status, MapStatus::kOk);
    EXPECT_GT(st.visited, 0u);
    for (const auto& [k, want] : expect) ASSERT_EQ(g->state(k), want) << "scan " << s;
  }
}

// Incremental fold (accumulate_changes) against the full sweep (accumulate) on twin global maps
// fed the same local map. Window fixed: equal everywhere after every fold, for ratios 1, 2 and 3.
// Window rolling: equal except in global slabs that straddled a trailing window edge (documented).
void compare_incremental_with_full_sweep(double global_res, bool rolling, unsigned seed) {
  auto local = small_local();
  GlobalMapConfig gc = gcfg(0.0);
  gc.resolution = global_res;
  gc.origin = Vec3(-20.0 * global_res, -20.0 * global_res, -6.0 * global_res);  // centred on the window
  auto full = std::make_unique<GlobalMap<40, 40, 12, 400>>(gc);
  auto inc = std::make_unique<GlobalMap<40, 40, 12, 400>>(gc);
  const auto r = static_cast<std::int32_t>(std::lround(global_res / 0.1));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<std::vector<std::int32_t>, 3> straddled;  // global slabs cut by a window edge
  std::size_t compared = 0;
  for (int s = 0; s < 12; ++s) {
    const Vec3 robot = rolling ? Vec3(0.23 * s - 1.0, 0.17 * s - 0.8, 0.04 * s) : Vec3(0.05, 0.05, 0.05);
    ASSERT_EQ(local->recenter(robot), MapStatus::kOk);
    const VoxelKey w = local->window_min();
    const std::array<std::int32_t, 3> wmin{w.x, w.y, w.z};
    const std::array<std::int32_t, 3> wn{32, 32, 16};
    for (std::size_t a = 0; a < 3; ++a) {
      for (const std::int32_t edge : {wmin[a], wmin[a] + wn[a]}) {
        if (edge % r != 0) straddled[a].push_back(irbl::map::detail::floor_div(edge, r));
      }
    }
    const Vec3 origin = rolling ? robot : robot + Vec3(0.6 * u(rng), 0.6 * u(rng), 0.2 * u(rng));
    std::vector<Vec3> pts;
    for (int i = 0; i < 300; ++i) pts.push_back(origin + 1.8 * Vec3(u(rng), u(rng), 0.4 * u(rng)));
    ASSERT_EQ(local->insert_scan(origin, pts).status, MapStatus::kOk);
    if (s % 2 == 1 && s != 11) continue;  // fold every other scan, and after the last
    ASSERT_EQ(full->accumulate(*local).status, MapStatus::kOk);
    const irbl::map::AccumulateStats st = inc->accumulate_changes(*local);
    ASSERT_EQ(st.status, MapStatus::kOk);
    const VoxelKey k0 = full->min_key();
    for (int x = 0; x < 40; ++x)
      for (int y = 0; y < 40; ++y)
        for (int z = 0; z < 12; ++z) {
          const VoxelKey g{k0.x + x, k0.y + y, k0.z + z};
          const auto cut = [&](std::size_t a, std::int32_t v) {
            return std::find(straddled[a].begin(), straddled[a].end(), v) != straddled[a].end();
          };
          if (rolling && (cut(0, g.x) || cut(1, g.y) || cut(2, g.z))) continue;
          ++compared;
          ASSERT_EQ(inc->state(g), full->state(g)) << "scan " << s << " voxel " << g.x << "," << g.y << "," << g.z;
        }
  }
  // Some global voxels were folded to known states, so the comparison is not over an empty map.
  std::size_t known = 0;
  const VoxelKey k0 = full->min_key();
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 40; ++y)
      for (int z = 0; z < 12; ++z) known += full->state(VoxelKey{k0.x + x, k0.y + y, k0.z + z}) != VoxelState::kUnknown;
  EXPECT_GT(known, 500u);
  EXPECT_GT(compared, 10000u);
}

TEST(GlobalMap, IncrementalFoldEqualsFullSweepWithTheWindowFixed) {
  for (const double res : {0.1, 0.2, 0.3}) compare_incremental_with_full_sweep(res, false, 11);
}

TEST(GlobalMap, IncrementalFoldEqualsFullSweepAwayFromRolledEdges) {
  for (const double res : {0.1, 0.2, 0.3}) compare_incremental_with_full_sweep(res, true, 12);
}

TEST(GlobalMap, IncrementalFoldTouchesOnlyChangedBlocks) {
  auto local = small_local();
  auto g = std::make_unique<SmallGlobal>(gcfg(0.0));
  const Vec3 robot(0.05, 0.05, 0.05);
  ASSERT_EQ(local->recenter(robot), MapStatus::kOk);
  const irbl::map::AccumulateStats first = g->accumulate_changes(*local);  // after construction: everything
  EXPECT_EQ(first.visited, g->accumulate(*local).visited);
  EXPECT_EQ(g->accumulate_changes(*local).visited, 0u);  // nothing changed since
  const std::vector<Vec3> one{robot + Vec3(0.5, 0.0, 0.0)};
  ASSERT_EQ(local->insert_scan(robot, one).status, MapStatus::kOk);
  const irbl::map::AccumulateStats st = g->accumulate_changes(*local);
  EXPECT_GT(st.changed, 0u);
  EXPECT_LE(st.visited, 8u * 8u);  // a short beam crosses a couple of 4^3 blocks of 2^3 voxels each
  VoxelKey hit{};
  ASSERT_TRUE(g->key_of_point(robot + Vec3(0.5, 0.0, 0.0), &hit));
  EXPECT_EQ(g->state(hit), VoxelState::kOccupied);
}

TEST(GlobalMap, ResolutionMismatchAndPoolExhaustionAreTyped) {
  LocalMapConfig lc;
  lc.resolution = 0.15;
  auto local = std::make_unique<LocalMap<32, 32, 16>>(lc);
  auto g = std::make_unique<SmallGlobal>(gcfg(0.0));
  EXPECT_EQ(g->accumulate(*local).status, MapStatus::kResolutionMismatch);

  auto tiny = std::make_unique<GlobalMap<40, 36, 12, 2>>(gcfg(0.0));
  const VoxelKey k0 = tiny->min_key();
  EXPECT_EQ(tiny->set_state(k0, VoxelState::kOccupied), MapStatus::kOk);
  EXPECT_EQ(tiny->set_state(VoxelKey{k0.x + 8, k0.y, k0.z}, VoxelState::kFree), MapStatus::kOk);
  EXPECT_EQ(tiny->set_state(VoxelKey{k0.x + 16, k0.y, k0.z}, VoxelState::kFree), MapStatus::kPoolExhausted);
  EXPECT_EQ(tiny->state(VoxelKey{k0.x + 16, k0.y, k0.z}), VoxelState::kUnknown);
  EXPECT_EQ(tiny->blocks_used(), 2u);
  EXPECT_EQ(tiny->pool_refusals(), 1u);
  EXPECT_EQ(tiny->set_state(VoxelKey{k0.x - 1, k0.y, k0.z}, VoxelState::kFree), MapStatus::kOutsideMap);
  tiny->clear();
  EXPECT_EQ(tiny->blocks_used(), 0u);
  EXPECT_EQ(tiny->state(k0), VoxelState::kUnknown);

  GlobalMapConfig bad = gcfg(5.0);  // 25 voxels: far over the 8-bit inflation count
  auto gb = std::make_unique<SmallGlobal>(bad);
  EXPECT_EQ(gb->status(), MapStatus::kBadConfig);
  EXPECT_EQ(gb->set_state(k0, VoxelState::kFree), MapStatus::kBadConfig);
}

// The block pool is left uninitialised at construction and a block is zeroed when taken. A map
// built on memory full of garbage, with clear() and re-use, must read exactly like a map whose
// pool was committed (zeroed) up front.
TEST(GlobalMap, BlocksTakenFromAnUninitialisedPoolReadAsFresh) {
  auto raw = std::make_unique<std::byte[]>(sizeof(SmallGlobal) + alignof(SmallGlobal));
  void* at = raw.get();
  std::size_t space = sizeof(SmallGlobal) + alignof(SmallGlobal);
  ASSERT_NE(std::align(alignof(SmallGlobal), sizeof(SmallGlobal), at, space), nullptr);
  std::memset(at, 0xA5, sizeof(SmallGlobal));
  SmallGlobal* dirty = ::new (at) SmallGlobal(gcfg(0.5));
  auto clean = std::make_unique<SmallGlobal>(gcfg(0.5));
  clean->commit_pool();
  std::mt19937 rng(11);
  const VoxelKey k0 = clean->min_key();
  for (int round = 0; round < 2; ++round) {
    for (int e = 0; e < 300; ++e) {
      const VoxelKey k{k0.x + static_cast<int>(rng() % 40), k0.y + static_cast<int>(rng() % 36),
                       k0.z + static_cast<int>(rng() % 12)};
      const VoxelState s = rng() % 3 == 0 ? VoxelState::kFree : VoxelState::kOccupied;
      ASSERT_EQ(dirty->set_state(k, s), clean->set_state(k, s));
    }
    ASSERT_EQ(dirty->blocks_used(), clean->blocks_used());
    ASSERT_GT(dirty->blocks_used(), 0u);
    for (int x = 0; x < 40; ++x)
      for (int y = 0; y < 36; ++y)
        for (int z = 0; z < 12; ++z) {
          const VoxelKey k{k0.x + x, k0.y + y, k0.z + z};
          ASSERT_EQ(dirty->state(k), clean->state(k));
          ASSERT_EQ(dirty->inflation_count(k), clean->inflation_count(k));
          ASSERT_EQ(dirty->classify(k), clean->classify(k));
        }
    dirty->clear();  // the second round re-takes blocks that hold the first round's values
    clean->clear();
  }
  dirty->~SmallGlobal();
}

}  // namespace
