// LiDAR -> marker detector -> constant-velocity KF on a neighbour flying a known trajectory.
// Stated error (40,000 pts/s, 10 Hz, sigma_range 2 cm, marker sphere r = 0.25 m at 3..7 m):
// from 1 s after confirmation, RMS position error <= 0.08 m and RMS velocity error <= 0.35 m/s; the track is
// confirmed within 0.5 s and keeps one id for the whole flight.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "alloc_guard.hpp"
#include "irbl/estimation/marker_detector.hpp"
#include "irbl/estimation/neighbour_tracker.hpp"
#include "irbl/models/lidar_sim.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::models;
using namespace irbl::estimation;

TEST(NeighbourSensing, TracksANeighbourOnAKnownTrajectory) {
  World w;  // a few trunks (low reflectivity: must never become tracks) and the ground
  w.add(Obstacle::cylinder(8.0, 3.0, 0.0, 8.0, 0.3));
  w.add(Obstacle::cylinder(-6.0, -5.0, 0.0, 8.0, 0.3));
  w.build_index();
  LidarConfig lc;
  lc.seed = 3;
  LidarSim lidar(lc);
  auto scan = std::make_unique<LidarScan>();
  MarkerDetectorConfig dc;
  dc.marker_radius = 0.25;
  auto detector = std::make_unique<MarkerDetector>(dc);
  NeighbourTracker tracker;
  MarkerDetections dets;
  NeighbourEstimates est;

  const Vec3 me(0.0, 0.0, 2.0);
  // Neighbour: circle of radius 5 m around me at 0.25 rad/s (1.25 m/s), climbing slowly.
  auto truth = [&](double t, Vec3* v) {
    const double a = 0.25 * t;
    *v = Vec3(-1.25 * std::sin(a), 1.25 * std::cos(a), 0.1);
    return Vec3(5.0 * std::cos(a), 5.0 * std::sin(a), 1.5 + 0.1 * t);
  };
  double e2 = 0.0, ev2 = 0.0;
  int n = 0;
  double confirmed_at = -1.0;
  std::uint32_t id = 0;
  std::uint64_t allocs = 0;
  for (int f = 0; f < 150; ++f) {
    const double t = 0.1 * f;
    Vec3 v;
    const RobotMarker other{truth(t, &v), 0.25, 230.0};
    irbl::test::AllocGuard guard;
    (void)lidar.scan(w, me, Eigen::Quaterniond::Identity(), std::span(&other, 1), static_cast<std::int64_t>(t * 1e9), scan.get());
    (void)detector->detect(scan->world_points(), scan->sensor_position, &dets);
    (void)tracker.update(t, dets.span());
    tracker.estimates(t, &est);
    allocs += guard.allocations();
    if (est.size() > 1) {
      for (const auto& tr : tracker.tracks())
        std::printf("t=%.1f track %u p=(%.2f %.2f %.2f) hits %u misses %u conf %d\n", t, tr.id, tr.p.x(), tr.p.y(), tr.p.z(),
                    tr.hits, tr.misses, tr.confirmed);
      for (const auto& d : dets) std::printf("  det (%.2f %.2f %.2f) n=%u\n", d.position.x(), d.position.y(), d.position.z(), d.points);
      std::printf("  truth (%.2f %.2f %.2f)\n", other.centre.x(), other.centre.y(), other.centre.z());
    }
    ASSERT_LE(est.size(), 1u) << "a false track at t = " << t;
    if (est.empty()) continue;
    if (confirmed_at < 0.0) {
      confirmed_at = t;
      id = est[0].id;
    }
    EXPECT_EQ(est[0].id, id);
    if (t - confirmed_at >= 1.0) {  // after the velocity has converged
      e2 += (est[0].position - other.centre).squaredNorm();
      ev2 += (est[0].velocity - v).squaredNorm();
      ++n;
    }
  }
  EXPECT_EQ(allocs, 0u);
  ASSERT_GE(confirmed_at, 0.0);
  EXPECT_LE(confirmed_at, 0.5);
  ASSERT_GT(n, 100);
  const double rms = std::sqrt(e2 / n), rms_v = std::sqrt(ev2 / n);
  std::printf("neighbour track: confirmed at %.1f s, RMS position %.3f m, RMS velocity %.3f m/s\n", confirmed_at, rms, rms_v);
  EXPECT_LE(rms, 0.08);
  EXPECT_LE(rms_v, 0.35);
}

}  // namespace
