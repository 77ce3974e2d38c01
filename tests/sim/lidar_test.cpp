// LiDAR simulator: returns against independent closed-form ray intersections, scan-pattern
// coverage over integration time, mount geometry, noise level, no heap use per frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "alloc_guard.hpp"
#include "irbl/models/lidar_sim.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::models;
constexpr double kDeg = std::numbers::pi / 180.0;

double entry_infinite_cylinder(const Vec3& o, const Vec3& d, double cx, double cy, double r) {
  const double hn = std::hypot(d.x(), d.y());
  if (hn == 0.0) return kNoHit;
  const double ux = d.x() / hn, uy = d.y() / hn;
  const double wx = cx - o.x(), wy = cy - o.y();
  const double along = wx * ux + wy * uy;
  const double perp = std::abs(wx * uy - wy * ux);
  if (perp > r) return kNoHit;
  const double s = along - std::sqrt(r * r - perp * perp);
  return s > 0.0 ? s / hn : kNoHit;
}

double entry_sphere(const Vec3& o, const Vec3& d, const Vec3& c, double r) {
  const Vec3 w = c - o;
  const double along = w.dot(d);
  const double perp2 = (w - along * d).squaredNorm();
  if (perp2 > r * r) return kNoHit;
  const double t = along - std::sqrt(r * r - perp2);
  return t > 0.0 ? t : kNoHit;
}

TEST(LidarSim, ReturnsMatchAnalyticCylinderSphereAndRobot) {
  World w;
  w.set_ground(false);
  w.add(Obstacle::cylinder(6.0, 0.0, -100.0, 100.0, 0.5));  // index 0: tall trunk ahead
  w.add(Obstacle::sphere(Vec3(0.0, 7.0, 2.0), 0.8));        // index 1: canopy ball to the left
  w.build_index();
  const RobotMarker robot{Vec3(-4.0, -3.0, 1.0), 0.3, 230.0};
  LidarConfig cfg;
  cfg.perfect = true;
  cfg.points_per_second = 200000.0;
  LidarSim lidar(cfg);
  auto scan = std::make_unique<LidarScan>();
  const Vec3 body(0.0, 0.0, 0.5);
  const std::uint64_t n0 = lidar.rays_emitted();
  ASSERT_EQ(lidar.scan(w, body, Eigen::Quaterniond::Identity(), std::span(&robot, 1), 0, scan.get()), LidarStatus::kOk);
  ASSERT_EQ(scan->emitted, 20000u);
  // Every return against the closed form along its own ray.
  std::size_t counts[3] = {0, 0, 0};
  for (std::size_t i = 0; i < scan->size; ++i) {
    const Vec3 d = (scan->world[i].p - body).normalized();
    const double r = (scan->world[i].p - body).norm();
    double want = kNoHit;
    if (scan->source[i] == 0) want = entry_infinite_cylinder(body, d, 6.0, 0.0, 0.5), ++counts[0];
    if (scan->source[i] == 1) want = entry_sphere(body, d, Vec3(0.0, 7.0, 2.0), 0.8), ++counts[1];
    if (scan->source[i] == kSourceRobot0) {
      want = entry_sphere(body, d, robot.centre, robot.radius);
      ++counts[2];
      EXPECT_GT(scan->world[i].reflectivity, 150.0);
    } else {
      EXPECT_LT(scan->world[i].reflectivity, 150.0);
    }
    ASSERT_NE(want, kNoHit) << i;
    EXPECT_NEAR(r, want, 1e-9) << i;
    EXPECT_NEAR(scan->sensor[i].p.norm(), r, 1e-9);
  }
  // And every ray the closed forms say hits produced exactly one return of that source.
  std::size_t expected[3] = {0, 0, 0};
  for (std::uint64_t n = n0; n < n0 + scan->emitted; ++n) {
    const Vec3 d = lidar.pattern_direction(n);
    const double tc = entry_infinite_cylinder(body, d, 6.0, 0.0, 0.5);
    const double ts = entry_sphere(body, d, Vec3(0.0, 7.0, 2.0), 0.8);
    const double tr = entry_sphere(body, d, robot.centre, robot.radius);
    expected[0] += tc <= 40.0 ? 1 : 0;
    expected[1] += ts <= 40.0 ? 1 : 0;
    expected[2] += tr <= 40.0 ? 1 : 0;
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(counts[k], expected[k]) << k;
    EXPECT_GT(counts[k], 10u) << k;
  }
  EXPECT_EQ(scan->size, counts[0] + counts[1] + counts[2]);
}

World enclosure() {  // a closed room: every ray returns
  World w;
  w.set_ground(true, -10.0);
  w.add(Obstacle::box(Vec3(-11, -11, -10), Vec3(11, -10, 10)));
  w.add(Obstacle::box(Vec3(-11, 10, -10), Vec3(11, 11, 10)));
  w.add(Obstacle::box(Vec3(-11, -11, -10), Vec3(-10, 11, 10)));
  w.add(Obstacle::box(Vec3(10, -11, -10), Vec3(11, 11, 10)));
  w.add(Obstacle::box(Vec3(-11, -11, 10), Vec3(11, 11, 11)));
  w.build_index();
  return w;
}

TEST(LidarSim, CoverageGrowsWithIntegrationTime) {
  // Bins of 2 x 2 deg over the 360 x 59 deg FoV. Stated level: >= 99 % of the bins are hit within
  // 1 s at the sim's default 40,000 pts/s, and coverage grows frame by frame (non-repetitive).
  const World w = enclosure();
  LidarConfig cfg;
  cfg.perfect = true;
  LidarSim lidar(cfg);
  auto scan = std::make_unique<LidarScan>();
  const int naz = 180, nel = 30;  // 59 deg / 2 deg -> 29.5: 30 bins, the last one half wide
  std::vector<char> hit(static_cast<std::size_t>(naz * nel), 0);
  std::vector<double> coverage;
  for (int f = 0; f < 10; ++f) {
    ASSERT_EQ(lidar.scan(w, Vec3::Zero(), Eigen::Quaterniond::Identity(), {}, f * 100000000LL, scan.get()), LidarStatus::kOk);
    ASSERT_EQ(scan->size, 4000u) << "every ray must return inside the room";
    for (std::size_t i = 0; i < scan->size; ++i) {
      const Vec3 d = scan->sensor[i].p.normalized();
      const double az = std::atan2(d.y(), d.x()) / kDeg + 180.0;
      const double el = std::asin(d.z()) / kDeg;
      ASSERT_GE(el, -7.0 - 1e-9);
      ASSERT_LE(el, 52.0 + 1e-9);
      const int a = std::min(naz - 1, static_cast<int>(az / 2.0));
      const int e = std::min(nel - 1, static_cast<int>((el + 7.0) / 2.0));
      hit[static_cast<std::size_t>(e * naz + a)] = 1;
    }
    double n = 0;
    for (char c : hit) n += c;
    coverage.push_back(n / static_cast<double>(hit.size()));
  }
  for (std::size_t k = 1; k < coverage.size(); ++k) {
    std::printf("coverage after %.1f s: %.4f\n", 0.1 * static_cast<double>(k + 1), coverage[k]);
    EXPECT_GE(coverage[k], coverage[k - 1]) << k;
    if (k < 4) {
      EXPECT_GT(coverage[k], coverage[k - 1]) << k;  // strictly, until it saturates
    }
  }
  EXPECT_LT(coverage.front(), 0.8);
  EXPECT_GE(coverage.back(), 0.99);
}

TEST(LidarSim, FrameTimingMountAndCapacity) {
  const World w = enclosure();
  LidarConfig cfg;
  cfg.perfect = true;
  cfg.mount_pitch_rad = 20.0 * kDeg;
  cfg.mount_offset = Vec3(0.1, 0.0, -0.05);
  LidarSim lidar(cfg);
  EXPECT_EQ(lidar.rays_per_frame(), 4000u);
  EXPECT_EQ(lidar.frame_period_ns(), 100000000);
  auto scan = std::make_unique<LidarScan>();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Vec3::UnitZ()));
  const Vec3 body(1.0, -2.0, 0.5);
  ASSERT_EQ(lidar.scan(w, body, q, {}, 5000, scan.get()), LidarStatus::kOk);
  const Vec3 o = body + q * cfg.mount_offset;
  const Eigen::Matrix3d R = (q * Eigen::AngleAxisd(20.0 * kDeg, Vec3::UnitY())).toRotationMatrix();
  double min_world_el = 90.0;
  for (std::size_t i = 0; i < scan->size; ++i) {
    EXPECT_LT((scan->world[i].p - (o + R * scan->sensor[i].p)).norm(), 1e-9);
    EXPECT_EQ(scan->world[i].t_ns, 5000 + static_cast<std::int64_t>(std::llround(static_cast<double>(i) * 25000.0)));
    min_world_el = std::min(min_world_el, std::asin((scan->world[i].p - o).normalized().z()) / kDeg);
  }
  EXPECT_LT(min_world_el, -7.0 - 15.0);  // the pitched-down sensor looks lower on the far side
  // More than the buffer holds: truncated, never overrun.
  LidarConfig big;
  big.points_per_second = 300000.0;
  LidarSim fast(big);
  EXPECT_EQ(fast.rays_per_frame(), irbl::cap::kMaxScanPoints);
  EXPECT_EQ(fast.scan(w, body, q, {}, 0, scan.get()), LidarStatus::kTruncated);
  EXPECT_EQ(scan->size, irbl::cap::kMaxScanPoints);
}

TEST(LidarSim, RangeNoiseHasConfiguredSigmaAndScanDoesNotAllocate) {
  const World w = enclosure();
  LidarConfig noisy;
  noisy.range_noise_sigma = 0.03;
  LidarConfig exact = noisy;
  exact.perfect = true;
  LidarSim a(noisy), b(exact);
  auto sa = std::make_unique<LidarScan>();
  auto sb = std::make_unique<LidarScan>();
  double sum2 = 0.0, sum = 0.0;
  std::size_t n = 0;
  irbl::test::AllocGuard guard;
  for (int f = 0; f < 10; ++f) {
    (void)a.scan(w, Vec3::Zero(), Eigen::Quaterniond::Identity(), {}, 0, sa.get());
    (void)b.scan(w, Vec3::Zero(), Eigen::Quaterniond::Identity(), {}, 0, sb.get());
    for (std::size_t i = 0; i < std::min(sa->size, sb->size); ++i) {
      const double e = sa->sensor[i].p.norm() - sb->sensor[i].p.norm();
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_EQ(guard.allocations(), 0u);
  ASSERT_EQ(n, 40000u);
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(sd, 0.03, 0.003);
}

}  // namespace
