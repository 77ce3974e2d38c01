// irbl::cell::obstacle_escape (p inside an obstacle's delta sphere): the analytic one-point case,
// minimality and safety of the step by brute force over random point sets, and the refusals
// (surrounded, keep-in face, planar cell).
#include "irbl/cell/obstacle_escape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using irbl::Vec3;
using irbl::cell::obstacle_escape;
using irbl::geom::HalfSpace;

TEST(ObstacleEscape, OnePointMovesStraightAwayToTheClearance) {
  const Vec3 p(0, 0, 1);
  const Vec3 o(0.3, 0, 1);
  const auto e = obstacle_escape(p, std::span<const Vec3>(&o, 1), 0.5, 0.1, 1.0, false, {});
  ASSERT_TRUE(e.found);
  EXPECT_NEAR(e.clearance, 0.3, 1e-12);
  // R = 0.6 from o, on the line through o and p: x = 0.3 - 0.6.
  EXPECT_NEAR((e.target - Vec3(-0.3, 0, 1)).norm(), 0.0, 1e-12);
}

TEST(ObstacleEscape, StepIsTheSmallestThatClearsEveryPointAndNeverHitsAnother) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double radius = 0.4, clearance = 0.1, big_r = radius + clearance, max_step = 0.8;
  int found = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vec3 p(u(rng), u(rng), 2.0 + u(rng));
    // A clump of points on one side of p (a trunk's surface voxels), some within radius of p.
    const Vec3 side = Vec3(u(rng), u(rng), 0.3 * u(rng)).normalized();
    std::vector<Vec3> pts;
    for (int k = 0; k < 12; ++k) pts.push_back(p + side * (0.25 + 0.3 * std::fabs(u(rng))) + 0.15 * Vec3(u(rng), u(rng), u(rng)));
    for (int k = 0; k < 3; ++k) pts.push_back(p + 1.2 * Vec3(u(rng), u(rng), u(rng)));  // stray points anywhere
    const auto e = obstacle_escape(p, pts, radius, clearance, max_step, false, {});
    if (!e.found) continue;
    ++found;
    const Vec3 dir = e.target - p;
    const double s = dir.norm();
    ASSERT_LE(s, max_step + 1e-12);
    auto clears = [&](const Vec3& q) {
      for (const Vec3& o : pts) {
        if ((p - o).norm() < big_r && (q - o).norm() < big_r - 1e-9) return false;
      }
      return true;
    };
    for (const Vec3& o : pts) ASSERT_GE((e.target - o).norm(), radius - 1e-12);  // never into another point
    ASSERT_TRUE(clears(e.target));
    // Minimal along its direction: a scan of shorter steps (brute force) finds none that clears.
    if (s > 1e-6) {
      const Vec3 un = dir / s;
      for (int k = 0; k < 200; ++k) {
        const double t = s * k / 200.0 - 1e-6;
        if (t < 0) continue;
        ASSERT_FALSE(clears(p + t * un)) << "trial " << trial << " step " << t << " of " << s;
      }
    }
  }
  EXPECT_GT(found, 100);  // the property is not vacuous
}

TEST(ObstacleEscape, RefusesWhenSurroundedTooFarOrLeavingAKeepInFace) {
  const Vec3 p(0, 0, 1);
  const Vec3 both[] = {Vec3(0.3, 0, 1), Vec3(-0.3, 0, 1)};
  EXPECT_FALSE(obstacle_escape(p, both, 0.5, 0.1, 1.0, false, {}).found);  // repulsion cancels
  const Vec3 one[] = {Vec3(0.3, 0, 1)};
  EXPECT_FALSE(obstacle_escape(p, one, 0.5, 0.1, 0.25, false, {}).found);  // needs a 0.3 m step
  EXPECT_TRUE(obstacle_escape(p, one, 0.5, 0.1, 0.31, false, {}).found);
  HalfSpace keep;  // x >= -0.1: n = -x, d = 0.1 (a neighbour's CWVD face behind the robot)
  keep.n = Vec3(-1, 0, 0);
  keep.d = 0.1;
  EXPECT_FALSE(obstacle_escape(p, one, 0.5, 0.1, 1.0, false, std::span<const HalfSpace>(&keep, 1)).found);
  keep.d = 0.5;  // x >= -0.5: the escape to x = -0.3 satisfies it
  EXPECT_TRUE(obstacle_escape(p, one, 0.5, 0.1, 1.0, false, std::span<const HalfSpace>(&keep, 1)).found);
}

TEST(ObstacleEscape, PlanarEscapeStaysInThePlane) {
  const Vec3 p(0, 0, 1);
  const Vec3 o(0.2, 0, 1.2);  // beside and above
  const auto e = obstacle_escape(p, std::span<const Vec3>(&o, 1), 0.4, 0.1, 1.0, true, {});
  ASSERT_TRUE(e.found);
  EXPECT_DOUBLE_EQ(e.target.z(), 1.0);
  // Horizontal offset x with (x - 0.2)^2 + 0.2^2 = 0.5^2, x < 0.
  EXPECT_NEAR(e.target.x(), 0.2 - std::sqrt(0.25 - 0.04), 1e-12);
  EXPECT_NEAR((e.target - o).norm(), 0.5, 1e-12);
}

}  // namespace
