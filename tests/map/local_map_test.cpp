// LocalMap: beam updates vs exact segment-voxel intersection, rolling window vs a big fixed grid
// fed the same scans, neighbour exclusion, log-odds clamping, queries vs brute force.
#include "irbl/map/local_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "brute_force.hpp"

namespace {

using irbl::StaticVector;
using irbl::Vec3;
using irbl::map::LocalMap;
using irbl::map::LocalMapConfig;
using irbl::map::MapStatus;
using irbl::map::NeighbourSphere;
using irbl::map::VoxelKey;
using irbl::map::VoxelState;
namespace bf = irbl::map::test;

using SmallMap = LocalMap<32, 32, 16>;

LocalMapConfig cfg(double max_range = 10.0) {
  LocalMapConfig c;
  c.resolution = 0.1;
  c.max_range = max_range;
  return c;
}

template <typename M>
void for_each_window_key(const M& m, auto&& f) {
  const VoxelKey w = m.window_min();
  for (int z = 0; z < static_cast<int>(M::kCellsZ); ++z)
    for (int y = 0; y < static_cast<int>(M::kCellsY); ++y)
      for (int x = 0; x < static_cast<int>(M::kCellsX); ++x) f(VoxelKey{w.x + x, w.y + y, w.z + z});
}

// One beam per scan into a cleared map; oracle: the exact segment-voxel set (some end points leave
// the 3.2 x 3.2 x 1.6 m window).
void expect_single_beams_exact(const LocalMapConfig& c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  auto m = std::make_unique<SmallMap>(c);
  ASSERT_EQ(m->status(), MapStatus::kOk);
  for (int trial = 0; trial < 60; ++trial) {
    m->clear();
    const Vec3 o(u(rng) * 0.5, u(rng) * 0.5, u(rng) * 0.2);
    const Vec3 p = o + Vec3(u(rng) * 2.0, u(rng) * 2.0, u(rng));
    const std::vector<Vec3> pts{p};
    const auto st = m->insert_scan(o, pts);
    ASSERT_EQ(st.status, MapStatus::kOk);
    std::set<bf::KeyTuple> expect_free = bf::segment_voxels(o, p, 0.1);
    const bf::KeyTuple end = bf::floor_key(p, 0.1);
    expect_free.erase(end);
    for_each_window_key(*m, [&](const VoxelKey& k) {
      const VoxelState s = m->state(k);
      if (bf::tup(k) == end) {
        EXPECT_EQ(s, VoxelState::kOccupied);
      } else if (expect_free.count(bf::tup(k))) {
        EXPECT_EQ(s, VoxelState::kFree) << "trial " << trial;
      } else {
        EXPECT_EQ(s, VoxelState::kUnknown) << "trial " << trial;
      }
    });
  }
}

TEST(LocalMap, SingleBeamMarksExactlyTheCrossedVoxels) { expect_single_beams_exact(cfg(), 3); }

TEST(LocalMap, MaxRangeBeamGivesNoHitAndStopsAtRange) {
  auto m = std::make_unique<SmallMap>(cfg(1.0));
  const Vec3 o(0.05, 0.05, 0.05);
  const std::vector<Vec3> pts{Vec3(1.45, 0.05, 0.05)};
  const auto st = m->insert_scan(o, pts);
  EXPECT_EQ(st.beyond_range, 1u);
  EXPECT_EQ(st.hits, 0u);
  EXPECT_EQ(m->occupied_count(), 0u);
  for (int x = 0; x < 10; ++x) EXPECT_EQ(m->state(VoxelKey{x, 0, 0}), VoxelState::kFree) << x;
  EXPECT_EQ(m->state(VoxelKey{10, 0, 0}), VoxelState::kUnknown);  // end voxel at 1.05 m: not a miss
  EXPECT_EQ(m->state(VoxelKey{14, 0, 0}), VoxelState::kUnknown);
}

TEST(LocalMap, LogOddsFollowTheClampedClosedForm) {
  auto m = std::make_unique<SmallMap>(cfg());
  const auto& lo = m->log_odds_model();
  const Vec3 o(0.05, 0.05, 0.05);
  const VoxelKey target{5, 0, 0};
  const std::vector<Vec3> hit{Vec3(0.55, 0.05, 0.05)};
  const std::vector<Vec3> pass{Vec3(1.05, 0.05, 0.05)};  // beam through target, end beyond it
  int expected = 0;
  bool known = false;
  std::mt19937 rng(11);
  for (int i = 0; i < 60; ++i) {
    const bool h = (rng() % 3) != 0;
    (void)m->insert_scan(o, h ? hit : pass);
    expected =
        std::clamp((known ? expected : 0) + (h ? lo.hit : lo.miss), static_cast<int>(lo.min), static_cast<int>(lo.max));
    known = true;
    ASSERT_EQ(static_cast<int>(m->log_odds(target)), expected) << i;
  }
  // Within one scan a hit wins and each voxel is updated once, even with many beams.
  auto m2 = std::make_unique<SmallMap>(cfg());
  std::vector<Vec3> many(50, Vec3(1.05, 0.05, 0.05));
  many.push_back(Vec3(0.55, 0.05, 0.05));
  (void)m2->insert_scan(o, many);
  EXPECT_EQ(m2->log_odds(target), lo.hit);
  EXPECT_EQ(m2->log_odds(VoxelKey{2, 0, 0}), lo.miss);
  // p(hit) with OctoMap's default 0.7 round-trips through the fixed point within 1/32 log-odds.
  EXPECT_NEAR(irbl::map::probability_of(lo.hit), 0.7, 0.01);
}

TEST(LocalMap, ReturnsInsideNeighboursAreNotHitsButClearTheBeam) {
  auto m = std::make_unique<SmallMap>(cfg());
  const Vec3 o(0.05, 0.05, 0.05);
  const std::vector<Vec3> pts{Vec3(1.05, 0.05, 0.05), Vec3(0.05, 1.05, 0.05)};
  const std::vector<NeighbourSphere> nb{{Vec3(1.2, 0.0, 0.0), 0.3}};
  const auto st = m->insert_scan(o, pts, nb);
  EXPECT_EQ(st.excluded, 1u);
  EXPECT_EQ(st.hits, 1u);
  EXPECT_EQ(m->state(VoxelKey{10, 0, 0}), VoxelState::kUnknown);
  EXPECT_EQ(m->state(VoxelKey{9, 0, 0}), VoxelState::kFree);
  EXPECT_EQ(m->state(VoxelKey{0, 10, 0}), VoxelState::kOccupied);
}

TEST(LocalMap, FreeSpaceIsClearedOnlyWithinFreeRange) {
  LocalMapConfig c = cfg();
  c.free_range = 0.5;
  auto m = std::make_unique<SmallMap>(c);
  ASSERT_EQ(m->status(), MapStatus::kOk);
  const Vec3 o(0.05, 0.05, 0.05);
  const std::vector<Vec3> pts{Vec3(1.25, 0.05, 0.05)};  // a hit 1.2 m along +x
  (void)m->insert_scan(o, pts);
  // Brute force: voxel x (centre 0.1 x + 0.05) is a miss when its whole extent along the beam lies
  // within 0.5 m of the sensor (the beam crosses x = 0..4: [0.0, 0.5)); beyond it stays unknown.
  for (int x = 0; x < 12; ++x) {
    const VoxelState want = x < 5 ? VoxelState::kFree : VoxelState::kUnknown;
    EXPECT_EQ(m->state(VoxelKey{x, 0, 0}), want) << x;
  }
  EXPECT_EQ(m->state(VoxelKey{12, 0, 0}), VoxelState::kOccupied);  // the hit is still recorded
  // free_range >= the beam: the whole beam, as before.
  auto full = std::make_unique<SmallMap>(cfg());
  (void)full->insert_scan(o, pts);
  for (int x = 0; x < 12; ++x) EXPECT_EQ(full->state(VoxelKey{x, 0, 0}), VoxelState::kFree) << x;
  c.free_range = 0.0;
  EXPECT_EQ(std::make_unique<SmallMap>(c)->status(), MapStatus::kBadConfig);
}

TEST(LocalMap, RejectsBadInputSafely) {
  auto m = std::make_unique<SmallMap>(cfg());
  const std::vector<Vec3> pts{Vec3(std::nan(""), 0, 0), Vec3(0.5, 0.0, 0.0)};
  auto st = m->insert_scan(Vec3(0.01, 0.01, 0.01), pts);
  EXPECT_EQ(st.status, MapStatus::kOk);
  EXPECT_EQ(st.rejected, 1u);
  EXPECT_EQ(st.hits, 1u);
  EXPECT_EQ(m->insert_scan(Vec3(50.0, 0, 0), pts).status, MapStatus::kSensorOutsideMap);
  EXPECT_EQ(m->insert_scan(Vec3(std::nan(""), 0, 0), pts).status, MapStatus::kBadInput);
  EXPECT_EQ(m->recenter(Vec3(std::nan(""), 0, 0)), MapStatus::kBadInput);
  LocalMapConfig bad = cfg();
  bad.resolution = -1.0;
  auto mb = std::make_unique<SmallMap>(bad);
  EXPECT_EQ(mb->status(), MapStatus::kBadConfig);
  EXPECT_EQ(mb->insert_scan(Vec3::Zero(), pts).status, MapStatus::kBadConfig);
  StaticVector<Vec3, 8> out;
  EXPECT_EQ(m->query_occupied(Vec3::Zero(), -1.0, out).status, MapStatus::kBadInput);
}

// Random scan around `robot`: returns on a few random "obstacle" spheres plus random far points.
std::vector<Vec3> random_scan(std::mt19937& rng, const Vec3& robot, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> r(0.2, 4.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    Vec3 d(u(rng), u(rng), 0.4 * u(rng));
    d.normalize();
    pts.push_back(robot + r(rng) * d);
  }
  return pts;
}

TEST(LocalMap, RollingWindowMatchesAFixedBigGrid) {
  // Oracle: a big non-rolling grid fed the same scans, in which every voxel outside the rolling
  // window is forgotten after each step (what the rolling window cannot hold). The trajectory goes
  // back and forth, so voxels leave and re-enter the rolling window.
  auto rolling = std::make_unique<SmallMap>(cfg(3.0));
  auto big = std::make_unique<LocalMap<64, 64, 32>>(cfg(3.0));
  std::mt19937 rng(5);
  for (int s = 0; s <= 24; ++s) {
    const Vec3 robot(1.5 * std::sin(0.33 * s), 1.3 * std::sin(0.25 * s + 1.0), 0.4 * std::sin(0.17 * s));
    ASSERT_EQ(rolling->recenter(robot), MapStatus::kOk);
    const std::vector<Vec3> pts = random_scan(rng, robot, 300);
    const std::vector<NeighbourSphere> nb{{robot + Vec3(0.8, 0.0, 0.0), 0.25}};
    ASSERT_EQ(rolling->insert_scan(robot, pts, nb).status, MapStatus::kOk);
    ASSERT_EQ(big->insert_scan(robot, pts, nb).status, MapStatus::kOk);
    for_each_window_key(*big, [&](const VoxelKey& k) {
      if (!rolling->in_window(k)) big->clear_voxel(k);
    });
    std::size_t occupied = 0;
    int mismatches = 0;
    for_each_window_key(*rolling, [&](const VoxelKey& k) {
      ASSERT_TRUE(big->in_window(k));
      if (rolling->log_odds(k) != big->log_odds(k)) ++mismatches;
      if (rolling->is_occupied(k)) ++occupied;
    });
    ASSERT_EQ(mismatches, 0) << "step " << s;
    ASSERT_EQ(occupied, rolling->occupied_count()) << "step " << s;
    ASSERT_EQ(big->occupied_count(), rolling->occupied_count()) << "step " << s;
  }
}

TEST(LocalMap, EarlyStoppingBeamsAloneAreExact) {
  // One beam per scan: nothing was cleared before it, so the backward walk covers the whole beam,
  // also for beams that leave the window (the walk then starts at the last voxel inside).
  LocalMapConfig c = cfg();
  c.early_stop_free_beams = true;
  expect_single_beams_exact(c, 13);
}

TEST(LocalMap, EarlyStoppingBeamsClearASubsetOfTheExactMap) {
  // Dense scans from one origin into an exact map and an early-stopping one. Oracle: the exact map.
  // The first scan gives the same occupied voxels (hits do not depend on the free walk); every scan,
  // the early map knows only voxels the exact map knows, and holds every voxel occupied that the
  // exact map does (it clears less). Over scans whose beams differ the skipped voxels get cleared by
  // later beams: 1 scan leaves 80 % of the exact free voxels free, 12 scans 97 %.
  LocalMapConfig exact_cfg = cfg(3.0);
  LocalMapConfig early_cfg = exact_cfg;
  early_cfg.early_stop_free_beams = true;
  using Map = LocalMap<64, 64, 32>;
  auto exact = std::make_unique<Map>(exact_cfg);
  auto early = std::make_unique<Map>(early_cfg);
  const Vec3 o(0.05, -0.03, 0.02);
  std::mt19937 rng(21);
  std::uint64_t exact_updates = 0, early_updates = 0;
  for (int scan = 0; scan < 12; ++scan) {
    const std::vector<Vec3> pts = random_scan(rng, o, 3000);
    const auto se = exact->insert_scan(o, pts);
    const auto sl = early->insert_scan(o, pts);
    ASSERT_EQ(se.hits, sl.hits);
    exact_updates += se.voxel_updates;
    early_updates += sl.voxel_updates;
    std::size_t free_exact = 0, free_early = 0, kept_longer = 0;
    for_each_window_key(*exact, [&](const VoxelKey& k) {
      const VoxelState a = exact->state(k);
      const VoxelState b = early->state(k);
      // Hits are the same; the early map clears stale hits of earlier scans less, so it keeps
      // every voxel the exact map holds occupied (first scan: exactly the same ones).
      if (a == VoxelState::kOccupied) {
        ASSERT_EQ(b, VoxelState::kOccupied) << "scan " << scan;
      }
      if (scan == 0) {
        ASSERT_EQ(a == VoxelState::kOccupied, b == VoxelState::kOccupied);
      }
      if (b == VoxelState::kOccupied && a != VoxelState::kOccupied) ++kept_longer;
      if (b != VoxelState::kUnknown) {
        ASSERT_NE(a, VoxelState::kUnknown) << "scan " << scan;
      }
      if (a == VoxelState::kFree) ++free_exact;
      if (b == VoxelState::kFree) ++free_early;
    });
    ASSERT_GT(free_exact, 0u);
    // The price: stale hits of earlier scans stay longer. These random scans hit new voxels every
    // time, so it is large here (measured: up to 1786 of 6547 occupied voxels, 27 %, from scan 3 on).
    EXPECT_LT(static_cast<double>(kept_longer), 0.35 * static_cast<double>(early->occupied_count()));
    const double ratio = static_cast<double>(free_early) / static_cast<double>(free_exact);
    if (scan == 0) {
      EXPECT_GT(ratio, 0.75);  // measured 0.796
    }
    if (scan == 11) {
      EXPECT_GT(ratio, 0.95);  // measured 0.969
    }
    EXPECT_LE(ratio, 1.0);
  }
  EXPECT_LT(early_updates, exact_updates);  // the point of it: fewer voxel visits
}

TEST(LocalMap, VoxelsThatLeaveTheWindowAreForgotten) {
  auto m = std::make_unique<SmallMap>(cfg());
  const std::vector<Vec3> pts{Vec3(1.0, 0.05, 0.05)};
  (void)m->insert_scan(Vec3(0.05, 0.05, 0.05), pts);
  const VoxelKey k{10, 0, 0};
  ASSERT_TRUE(m->is_occupied(k));
  ASSERT_EQ(m->recenter(Vec3(-2.0, 0.0, 0.0)), MapStatus::kOk);  // k leaves (window -3.6..-0.4)
  EXPECT_FALSE(m->in_window(k));
  ASSERT_EQ(m->recenter(Vec3(0.0, 0.0, 0.0)), MapStatus::kOk);
  EXPECT_EQ(m->state(k), VoxelState::kUnknown);
  EXPECT_EQ(m->occupied_count(), 0u);
  ASSERT_EQ(m->recenter(Vec3(1000.0, 0.0, 0.0)), MapStatus::kOk);  // jump: everything cleared
  EXPECT_EQ(m->occupied_count(), 0u);
}

std::vector<Vec3> brute_occupied(const SmallMap& m, auto&& inside) {
  std::vector<Vec3> out;
  for_each_window_key(m, [&](const VoxelKey& k) {
    const Vec3 c((k.x + 0.5) * 0.1, (k.y + 0.5) * 0.1, (k.z + 0.5) * 0.1);
    if (m.is_occupied(k) && inside(c)) out.push_back(c);
  });
  return out;
}

std::vector<double> sorted_distances(const auto& pts, const Vec3& ref) {
  std::vector<double> d;
  for (const Vec3& p : pts) d.push_back((p - ref).norm());
  std::sort(d.begin(), d.end());
  return d;
}

// A truncated query kept exactly the nearest K of `all` to `ref` (compared as sorted distances).
template <std::size_t K>
void expect_nearest_k(const StaticVector<Vec3, K>& got_points, const std::vector<Vec3>& all, const Vec3& ref) {
  const std::vector<double> want = sorted_distances(all, ref);
  const std::vector<double> got = sorted_distances(got_points, ref);
  ASSERT_EQ(got.size(), K);
  for (std::size_t i = 0; i < K; ++i) EXPECT_NEAR(got[i], want[i], 1e-12);
}

TEST(LocalMap, BallAndBoxQueriesMatchBruteForce) {
  auto m = std::make_unique<SmallMap>(cfg());
  std::mt19937 rng(9);
  for (int s = 0; s < 5; ++s) {
    (void)m->recenter(Vec3(0.3 * s, -0.1 * s, 0.0));
    (void)m->insert_scan(Vec3(0.3 * s, -0.1 * s, 0.0), random_scan(rng, Vec3(0.3 * s, -0.1 * s, 0.0), 2000));
  }
  ASSERT_GT(m->occupied_count(), 500u);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int q = 0; q < 30; ++q) {
    const Vec3 c(u(rng), u(rng), 0.3 * u(rng));
    const double radius = 0.3 + std::fabs(u(rng));
    const auto in_ball = [&](const Vec3& p) { return (p - c).squaredNorm() <= radius * radius; };
    const std::vector<Vec3> all = brute_occupied(*m, in_ball);
    StaticVector<Vec3, 4096> big_out;
    const auto r = m->query_occupied(c, radius, big_out);
    ASSERT_LE(all.size(), 4096u);
    EXPECT_EQ(r.status, MapStatus::kOk);
    EXPECT_EQ(r.found, all.size());
    EXPECT_EQ(sorted_distances(big_out, c), sorted_distances(all, c));
    // Over capacity: exactly the nearest 32 distances.
    StaticVector<Vec3, 32> small_out;
    const auto rs = m->query_occupied(c, radius, small_out);
    if (all.size() > 32) {
      EXPECT_EQ(rs.status, MapStatus::kTruncated);
      expect_nearest_k(small_out, all, c);
    }
    // Box.
    const Vec3 lo = c - Vec3(radius, 0.5 * radius, 0.3);
    const Vec3 hi = c + Vec3(0.7 * radius, radius, 0.2);
    const auto in_box = [&](const Vec3& p) {
      return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    };
    const std::vector<Vec3> allb = brute_occupied(*m, in_box);
    StaticVector<Vec3, 4096> box_out;
    const auto rb = m->query_occupied_box(lo, hi, box_out);
    EXPECT_EQ(rb.found, allb.size());
    EXPECT_EQ(sorted_distances(box_out, c), sorted_distances(allb, c));
    // Box over capacity: the nearest 32 to the box centre.
    StaticVector<Vec3, 32> small_box;
    const auto rbs = m->query_occupied_box(lo, hi, small_box);
    EXPECT_EQ(rbs.found, allb.size());
    if (allb.size() > 32) expect_nearest_k(small_box, allb, 0.5 * (lo + hi));
  }
}

// Regions larger than the window, from off-grid centres, after the window rolled so the ring
// wraps: the first and last world blocks of a range share storage and each keeps its own voxels.
TEST(LocalMap, WindowSizedQueriesOverWrappedRingMatchBruteForce) {
  auto m = std::make_unique<SmallMap>(cfg());
  std::mt19937 rng(21);
  for (int s = 0; s < 6; ++s) {
    const Vec3 o(0.37 * s, 0.23 * s, 0.05 * s);
    (void)m->recenter(o);
    (void)m->insert_scan(o, random_scan(rng, o, 1500));
  }
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int q = 0; q < 20; ++q) {
    const Vec3 c = Vec3(1.85, 1.15, 0.25) + Vec3(u(rng), u(rng), u(rng));
    for (const double radius : {2.0, 5.0}) {
      const auto in_ball = [&](const Vec3& p) { return (p - c).squaredNorm() <= radius * radius; };
      const std::vector<Vec3> all = brute_occupied(*m, in_ball);
      StaticVector<Vec3, 4096> out;
      const auto r = m->query_occupied(c, radius, out);
      ASSERT_EQ(r.found, all.size());
      EXPECT_EQ(sorted_distances(out, c), sorted_distances(all, c));
      StaticVector<Vec3, 100> few;
      const auto rf = m->query_occupied(c, radius, few);
      ASSERT_EQ(rf.found, all.size());
      if (all.size() > 100) {
        EXPECT_EQ(rf.status, MapStatus::kTruncated);
        expect_nearest_k(few, all, c);
      }
    }
  }
}

}  // namespace
