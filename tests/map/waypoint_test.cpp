// Moving waypoint (paper Fig. 6) against closed forms on simple paths and a dense-sampling oracle
// on random paths.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "irbl/map/waypoint.hpp"

namespace {

using irbl::Vec3;
using irbl::map::WaypointConfig;
using irbl::map::WaypointStatus;

struct NothingBlocked {
  bool blocked_at(const Vec3&) const { return false; }
};
struct BlockedBeyondX {
  double x;
  bool blocked_at(const Vec3& p) const { return p.x() > x; }
};

TEST(Waypoint, LookaheadAlongAStraightPath) {
  const std::vector<Vec3> path{Vec3(0, 0, 0), Vec3(10, 0, 0)};
  WaypointConfig c;
  c.lookahead = 2.0;
  c.r_s = 5.0;
  auto r = irbl::map::select_waypoint(path, Vec3(2.0, 0.5, 0.0), c, NothingBlocked{});
  EXPECT_EQ(r.status, WaypointStatus::kOk);
  EXPECT_NEAR((r.wp - Vec3(4.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(r.limited_by_r_s);
  // Past the end: the end point.
  r = irbl::map::select_waypoint(path, Vec3(9.5, 0.0, 0.0), c, NothingBlocked{});
  EXPECT_NEAR((r.wp - Vec3(10.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
  // Look-ahead longer than r_s: the point of the path at distance r_s.
  c.lookahead = 8.0;
  r = irbl::map::select_waypoint(path, Vec3(2.0, 0.5, 0.0), c, NothingBlocked{});
  EXPECT_TRUE(r.limited_by_r_s);
  EXPECT_NEAR(r.wp.x(), 2.0 + std::sqrt(25.0 - 0.25), 1e-9);
  EXPECT_NEAR((r.wp - Vec3(2.0, 0.5, 0.0)).norm(), 5.0, 1e-9);
}

// Corner cap, closed form on an L-shaped path (corner at (6, 0)): far from the corner the full
// look-ahead applies; once the corner is more than corner_lookahead ahead the waypoint stops at
// it; within corner_lookahead of it, the waypoint passes it (up to the next corner or the end).
TEST(Waypoint, CornerCapStopsAtTheNextCorner) {
  const std::vector<Vec3> path{Vec3(0, 0, 0), Vec3(6, 0, 0), Vec3(6, 6, 0), Vec3(12, 6, 0)};
  WaypointConfig c;
  c.lookahead = 5.0;
  c.r_s = 5.0;
  c.corner_lookahead = 2.0;
  // Robot at x = 0.5: lookahead point x = 5.5 is before the corner (arc 6 > 0.5 + 2): not capped.
  auto r = irbl::map::waypoint_on_path(path, Vec3(0.5, 0, 0), c);
  EXPECT_NEAR((r.wp - Vec3(5.5, 0, 0)).norm(), 0.0, 1e-12);
  // Robot at x = 3: uncapped it would be (6, 2) round the corner; capped at the corner (6, 0).
  r = irbl::map::waypoint_on_path(path, Vec3(3, 0, 0), c);
  EXPECT_NEAR((r.wp - Vec3(6, 0, 0)).norm(), 0.0, 1e-12);
  // Robot at x = 4.5 (corner 1.5 ahead < 2): passes it; the next corner (arc 12) is beyond
  // 4.5 + 5, so the look-ahead point (6, 3.5) stands.
  r = irbl::map::waypoint_on_path(path, Vec3(4.5, 0, 0), c);
  EXPECT_NEAR((r.wp - Vec3(6, 3.5, 0)).norm(), 0.0, 1e-12);
  // Off: the look-ahead point round the corner.
  c.corner_lookahead = 0.0;
  r = irbl::map::waypoint_on_path(path, Vec3(3, 0, 0), c);
  EXPECT_NEAR((r.wp - Vec3(6, 2, 0)).norm(), 0.0, 1e-12);
}

TEST(Waypoint, RadiusLimitOnALaterSegmentAndOffPath) {
  const std::vector<Vec3> path{Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 10, 0)};
  WaypointConfig c;
  c.lookahead = 9.0;
  c.r_s = 4.0;
  const Vec3 robot(1.0, 0.0, 0.0);
  auto r = irbl::map::select_waypoint(path, robot, c, NothingBlocked{});
  // On x = 3: (3-1)^2 + y^2 = 16 -> y = sqrt(12).
  EXPECT_NEAR((r.wp - Vec3(3.0, std::sqrt(12.0), 0.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.arc, 3.0 + std::sqrt(12.0), 1e-9);
  // Off the path by 7 m: radial clamp toward the projection.
  r = irbl::map::select_waypoint(path, Vec3(-7.0, 0.0, 0.0), c, NothingBlocked{});
  EXPECT_NEAR((r.wp - Vec3(-3.0, 0.0, 0.0)).norm(), 0.0, 1e-9);
}

TEST(Waypoint, ClampedBackToFreeSpace) {
  const std::vector<Vec3> path{Vec3(0, 0, 0), Vec3(10, 0, 0)};
  WaypointConfig c;
  c.lookahead = 2.0;
  c.clamp_step = 0.1;
  auto r = irbl::map::select_waypoint(path, Vec3(2.0, 0.0, 0.0), c, BlockedBeyondX{3.05});
  EXPECT_EQ(r.status, WaypointStatus::kOk);
  EXPECT_TRUE(r.moved_to_free);
  EXPECT_LE(r.wp.x(), 3.05);
  EXPECT_GT(r.wp.x(), 2.95);
  r = irbl::map::select_waypoint(path, Vec3(2.0, 0.0, 0.0), c, BlockedBeyondX{-1.0});
  EXPECT_EQ(r.status, WaypointStatus::kNoFreePoint);
  EXPECT_EQ(r.wp, Vec3(2.0, 0.0, 0.0));
}

TEST(Waypoint, BadInputsAreTyped) {
  WaypointConfig c;
  const std::vector<Vec3> empty;
  auto r = irbl::map::select_waypoint(empty, Vec3(1, 2, 3), c, NothingBlocked{});
  EXPECT_EQ(r.status, WaypointStatus::kEmptyPath);
  EXPECT_EQ(r.wp, Vec3(1, 2, 3));
  const std::vector<Vec3> path{Vec3(0, 0, 0), Vec3(1, 0, 0)};
  r = irbl::map::select_waypoint(path, Vec3(std::nan(""), 0, 0), c, NothingBlocked{});
  EXPECT_EQ(r.status, WaypointStatus::kBadInput);
  c.r_s = -1.0;
  r = irbl::map::select_waypoint(path, Vec3(0, 0, 0), c, NothingBlocked{});
  EXPECT_EQ(r.status, WaypointStatus::kBadInput);
  const std::vector<Vec3> single{Vec3(0.5, 0, 0)};
  r = irbl::map::select_waypoint(single, Vec3(0, 0, 0), WaypointConfig{}, NothingBlocked{});
  EXPECT_EQ(r.status, WaypointStatus::kOk);
  EXPECT_EQ(r.wp, Vec3(0.5, 0, 0));
}

TEST(Waypoint, MatchesDenseSamplingOnRandomPaths) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Vec3> path{Vec3(u(rng), u(rng), 0.2 * u(rng))};
    for (int i = 0; i < 6; ++i) path.push_back(path.back() + Vec3(u(rng), u(rng), 0.2 * u(rng)) * 0.5);
    const Vec3 robot = path[0] + Vec3(u(rng), u(rng), 0.1 * u(rng)) * 0.3;
    WaypointConfig c;
    c.lookahead = 1.0 + std::fabs(u(rng));
    c.r_s = 1.0 + 0.5 * std::fabs(u(rng));
    const auto r = irbl::map::select_waypoint(path, robot, c, NothingBlocked{});
    ASSERT_EQ(r.status, WaypointStatus::kOk);
    EXPECT_LE((r.wp - robot).norm(), c.r_s + 1e-9);
    // Oracle: dense samples of the path by arc length.
    std::vector<Vec3> samples;
    std::vector<double> arcs;
    double arc = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const double len = (path[i + 1] - path[i]).norm();
      const int n = std::max(1, static_cast<int>(len / 1e-3));
      for (int k = 0; k < n; ++k) {
        samples.push_back(path[i] + (path[i + 1] - path[i]) * (static_cast<double>(k) / n));
        arcs.push_back(arc + len * k / n);
      }
      arc += len;
    }
    samples.push_back(path.back());
    arcs.push_back(arc);
    std::size_t ip = 0;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if ((samples[i] - robot).norm() < (samples[ip] - robot).norm()) ip = i;
    if ((samples[ip] - robot).norm() > c.r_s) continue;  // off-path case tested above
    const double s_c = std::min(arcs[ip] + c.lookahead, arc);
    std::size_t iw = ip;
    while (iw + 1 < samples.size() && arcs[iw + 1] <= s_c && (samples[iw + 1] - robot).norm() <= c.r_s) ++iw;
    EXPECT_NEAR((r.wp - samples[iw]).norm(), 0.0, 3e-3) << "trial " << trial;
  }
}

}  // namespace
