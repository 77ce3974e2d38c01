// Marker detector and neighbour tracker (core estimation) against independent oracles:
// brute-force connected components, the closed-form visible-surface bias, a textbook 6-state
// Kalman filter with full matrices, and seeded scenario checks of the track life cycle.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"
#include "irbl/estimation/marker_detector.hpp"
#include "irbl/estimation/neighbour_tracker.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::estimation;

// Returns of a LiDAR at `o` on a sphere (c, r): rays drawn uniformly in solid angle inside the
// cone that subtends the sphere, intersected with it (what a dense scan pattern produces).
std::vector<ScanPoint> sphere_returns(std::mt19937& rng, const Vec3& o, const Vec3& c, double r, int n, double refl) {
  std::vector<ScanPoint> pts;
  const Vec3 w = (c - o).normalized();
  const double D = (c - o).norm();
  const double cos_max = std::sqrt(1.0 - (r / D) * (r / D));
  const Vec3 u = w.unitOrthogonal();
  const Vec3 v = w.cross(u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  while (static_cast<int>(pts.size()) < n) {
    const double ct = 1.0 - U(rng) * (1.0 - cos_max);
    const double st = std::sqrt(1.0 - ct * ct);
    const double a = 2.0 * std::numbers::pi * U(rng);
    const Vec3 d = ct * w + st * (std::cos(a) * u + std::sin(a) * v);
    const Vec3 oc = o - c;
    const double b = oc.dot(d);
    const double disc = b * b - (oc.squaredNorm() - r * r);
    if (disc < 0.0) continue;
    pts.push_back({o + (-b - std::sqrt(disc)) * d, refl, 0});
  }
  return pts;
}

TEST(MarkerDetector, ClustersEqualBruteForceConnectedComponents) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-10.0, 10.0);
  std::normal_distribution<double> N(0.0, 0.15);
  MarkerDetectorConfig cfg;
  cfg.merge_gain = 0.0;            // plain single linkage
  cfg.max_cluster_extent = 1e9;
  cfg.split_extent = 0.0;
  cfg.min_range = 0.0;
  auto det = std::make_unique<MarkerDetector>(cfg);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<ScanPoint> pts;
    for (int b = 0; b < 8; ++b) {  // blobs of bright points plus dim clutter
      const Vec3 c(U(rng), U(rng), U(rng));
      for (int k = 0; k < 12; ++k) pts.push_back({c + Vec3(N(rng), N(rng), N(rng)), 200.0, 0});
    }
    for (int k = 0; k < 60; ++k) pts.push_back({Vec3(U(rng), U(rng), U(rng)), k % 4 == 0 ? 220.0 : 40.0, 0});
    MarkerDetections out;
    ASSERT_EQ(det->detect(pts, Vec3::Zero(), &out), DetectorStatus::kOk);
    // Oracle: BFS over the bright points, O(n^2).
    std::vector<int> bright;
    for (int i = 0; i < static_cast<int>(pts.size()); ++i)
      if (pts[static_cast<std::size_t>(i)].reflectivity >= 150.0) bright.push_back(i);
    std::vector<int> label(bright.size(), -1);
    std::vector<int> sizes;
    for (std::size_t s = 0; s < bright.size(); ++s) {
      if (label[s] >= 0) continue;
      const int id = static_cast<int>(sizes.size());
      sizes.push_back(0);
      std::vector<std::size_t> stack{s};
      label[s] = id;
      while (!stack.empty()) {
        const std::size_t a = stack.back();
        stack.pop_back();
        ++sizes.back();
        for (std::size_t b = 0; b < bright.size(); ++b)
          if (label[b] < 0 && (pts[static_cast<std::size_t>(bright[a])].p - pts[static_cast<std::size_t>(bright[b])].p).norm() <= cfg.cluster_tolerance) {
            label[b] = id;
            stack.push_back(b);
          }
      }
    }
    const std::size_t expect = std::min(sizes.size(), irbl::cap::kMaxMarkerDetections);
    ASSERT_EQ(out.size(), expect) << "trial " << trial;
    std::vector<int> got;
    for (const MarkerDetection& d : out) got.push_back(static_cast<int>(d.points));
    std::sort(got.begin(), got.end());
    std::sort(sizes.begin(), sizes.end());
    if (sizes.size() <= irbl::cap::kMaxMarkerDetections) {
      EXPECT_EQ(got, sizes) << "trial " << trial;
    }
  }
}

TEST(MarkerDetector, BiasCorrectionRemovesTheVisibleSurfaceOffset) {
  // The mean depth of the visible cap sampled uniformly in angle is 2r/3 in front of the centre
  // (far field); the corrected centre must be unbiased and the raw centroid biased by ~2r/3.
  std::mt19937 rng(2);
  const double r = 0.25;
  MarkerDetectorConfig cfg;
  cfg.marker_radius = r;
  auto det = std::make_unique<MarkerDetector>(cfg);
  const Vec3 o(0.0, 0.0, 1.0);
  for (const Vec3& c : {Vec3(6.0, 1.0, 1.5), Vec3(-3.0, 4.0, 0.5), Vec3(0.5, -10.0, 2.0)}) {
    Vec3 err_sum = Vec3::Zero();
    double raw_bias = 0.0;
    const int frames = 200;
    for (int f = 0; f < frames; ++f) {
      const auto pts = sphere_returns(rng, o, c, r, 6, 230.0);
      MarkerDetections out;
      ASSERT_EQ(det->detect(pts, o, &out), DetectorStatus::kOk);
      ASSERT_EQ(out.size(), 1u);
      err_sum += out[0].position - c;
      raw_bias += (c - out[0].centroid).dot((c - o).normalized());
    }
    EXPECT_LT((err_sum / frames).norm(), 0.015) << c.transpose();
    EXPECT_NEAR(raw_bias / frames, 2.0 * r / 3.0, 0.02) << c.transpose();
  }
}

TEST(MarkerDetector, SizedForItsMarkerKeepsEveryViewOfTheSphere) {
  // Oracle: the brute-force bounding-box diagonal of dense returns of a sphere seen from close up
  // along an axis, a face diagonal, a space diagonal and from above. Every view must fit
  // marker_sphere_extent(r), and a detector sized with size_for_marker must report the robot.
  std::mt19937 rng(5);
  for (const double r : {0.2, 0.5, 1.0}) {
    MarkerDetectorConfig cfg;
    size_for_marker(cfg, r);
    auto det = std::make_unique<MarkerDetector>(cfg);
    const Vec3 c(0.0, 0.0, 2.0);
    for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(0, 0, 1)}) {
      for (const double D : {1.3 * r + 0.3, 2.6 * r, 8.0 * r}) {
        const Vec3 o = c - D * dir.normalized();
        const auto pts = sphere_returns(rng, o, c, r, 3000, 230.0);
        Vec3 lo = pts[0].p, hi = pts[0].p;
        for (const ScanPoint& q : pts) {
          lo = lo.cwiseMin(q.p);
          hi = hi.cwiseMax(q.p);
        }
        EXPECT_LE((hi - lo).norm(), marker_sphere_extent(r) + 1e-9) << "r " << r << " D " << D;
        MarkerDetections out;
        ASSERT_EQ(det->detect(pts, o, &out), DetectorStatus::kOk);
        EXPECT_EQ(out.size(), 1u) << "r " << r << " D " << D << " dir " << dir.transpose();
        EXPECT_EQ(det->rejected_wide(), 0u);
      }
    }
  }
  // The rule used before (extent <= 2r + 0.5) dropped a 1 m marker seen from 2.6 m along an axis,
  // and says so in the counter: that neighbour went untracked (N = 10 crossing, delta = 1: 1 of 10
  // robots at the goal; 10 of 10 with the sized filter).
  MarkerDetectorConfig old_cfg;
  old_cfg.marker_radius = 1.0;
  old_cfg.max_cluster_extent = 2.0 * 1.0 + 0.5;
  auto old_det = std::make_unique<MarkerDetector>(old_cfg);
  const Vec3 o(-2.6, 0.0, 2.0);
  const auto pts = sphere_returns(rng, o, Vec3(0.0, 0.0, 2.0), 1.0, 3000, 230.0);
  MarkerDetections out;
  ASSERT_EQ(old_det->detect(pts, o, &out), DetectorStatus::kOk);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(old_det->rejected_wide(), 1u);
}

TEST(MarkerDetector, RejectsSelfReturnsLargeReflectorsAndBadInput) {
  MarkerDetector det;
  MarkerDetections out;
  std::vector<ScanPoint> pts = {{Vec3(0.1, 0, 0), 250.0, 0}};  // own frame, inside min_range
  // A 20 m strip of reflective tape: too large to split into marker-sized parts, so no robot (a
  // 2 m sign would be split into a few and taken as robots: see CloseRobotsAreSplit...).
  for (int k = 0; k < 400; ++k) pts.push_back({Vec3(5.0, -10.0 + 0.05 * k, 0.0), 250.0, 0});
  EXPECT_EQ(det.detect(pts, Vec3::Zero(), &out), DetectorStatus::kOk);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(det.rejected_wide(), 1u);  // the strip is counted, the self return is not a cluster
  EXPECT_EQ(det.detect(pts, Vec3(NAN, 0, 0), &out), DetectorStatus::kBadInput);
  EXPECT_TRUE(out.empty());
}

// Textbook constant-velocity KF with full 6x6 matrices: the oracle for the shared-P filter.
struct FullKf {
  Eigen::Matrix<double, 6, 1> x;
  Eigen::Matrix<double, 6, 6> P;
  double t;
  void predict(double tn, double q) {
    const double dt = tn - t;
    Eigen::Matrix<double, 6, 6> F = Eigen::Matrix<double, 6, 6>::Identity();
    F.block<3, 3>(0, 3) = dt * Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
    Q.block<3, 3>(0, 0) = q * dt * dt * dt / 3.0 * Eigen::Matrix3d::Identity();
    Q.block<3, 3>(0, 3) = q * dt * dt / 2.0 * Eigen::Matrix3d::Identity();
    Q.block<3, 3>(3, 0) = q * dt * dt / 2.0 * Eigen::Matrix3d::Identity();
    Q.block<3, 3>(3, 3) = q * dt * Eigen::Matrix3d::Identity();
    x = F * x;
    P = F * P * F.transpose() + Q;
    t = tn;
  }
  void update(const Vec3& z, double R) {
    Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
    H.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d S = H * P * H.transpose() + R * Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 6, 3> K = P * H.transpose() * S.inverse();
    x += K * (z - H * x);
    P = (Eigen::Matrix<double, 6, 6>::Identity() - K * H) * P;
  }
};

// Robots flying close together (not touching) chain into one single-linkage cluster: each must
// still get its own detection. Oracle: the true centres.
TEST(MarkerDetector, CloseRobotsAreSplitIntoOneDetectionEach) {
  std::mt19937 rng(13);
  const Vec3 o(0, 0, 0);
  MarkerDetectorConfig cfg;
  size_for_marker(cfg, 0.2);
  auto det = std::make_unique<MarkerDetector>(cfg);
  for (const double gap : {0.45, 0.6, 0.8}) {  // centre spacing; contact at 2 delta = 0.4
    for (const int count : {2, 3, 5}) {
      std::vector<Vec3> centres;
      std::vector<ScanPoint> pts;
      for (int k = 0; k < count; ++k) {
        centres.push_back(Vec3(3.0, gap * (k - 0.5 * (count - 1)), 0.3 * (k % 2)));
        const std::vector<ScanPoint> s = sphere_returns(rng, o, centres.back(), 0.2, 60, 200.0);
        pts.insert(pts.end(), s.begin(), s.end());
      }
      MarkerDetections out;
      (void)det->detect(pts, o, &out);
      ASSERT_EQ(out.size(), centres.size()) << count << " robots " << gap << " m apart";
      for (const Vec3& c : centres) {
        double best = 1e9;
        for (const MarkerDetection& d : out) best = std::min(best, (d.position - c).norm());
        EXPECT_LT(best, 0.15) << count << " robots " << gap << " m apart";  // 2-means misassigns a few rim returns
      }
      // Surfaces closer than the 0.35 m cluster tolerance chain (0.45 and 0.6 m); at 0.8 m they do not.
      EXPECT_EQ(det->split_clusters(), gap < 0.75 ? 1u : 0u) << count << " robots " << gap << " m apart";
    }
  }
}

// More bright returns than kMaxMarkerPoints: the nearest are clustered, never the scan's first.
// Oracle: the returns sorted by range.
TEST(MarkerDetector, OverCapacityKeepsTheNearestReturns) {
  std::mt19937 rng(9);
  const Vec3 o(0, 0, 0);
  // Markers at 2, 4, 6 and 9 m, 1,600 returns each (6,400 > 4,096), interleaved in scan order.
  const std::vector<Vec3> centres{Vec3(9, 0, 0), Vec3(0, 6, 0), Vec3(-4, 0, 0), Vec3(0, -2, 0)};
  std::vector<ScanPoint> pts;
  for (const Vec3& c : centres) {
    const std::vector<ScanPoint> s = sphere_returns(rng, o, c, 0.2, 1600, 200.0);
    pts.insert(pts.end(), s.begin(), s.end());
  }
  std::shuffle(pts.begin(), pts.end(), rng);
  ASSERT_GT(pts.size(), irbl::cap::kMaxMarkerPoints);
  auto det = std::make_unique<MarkerDetector>();
  MarkerDetections out;
  EXPECT_EQ(det->detect(pts, o, &out), DetectorStatus::kTooManyPoints);
  EXPECT_TRUE(det->points_overflowed());
  std::vector<double> ranges;
  for (const ScanPoint& s : pts) ranges.push_back((s.p - o).norm());
  std::sort(ranges.begin(), ranges.end());
  const double r_cap = ranges[irbl::cap::kMaxMarkerPoints - 1];
  // Every return nearer than kept_range was clustered, and kept_range is within one bin of the
  // capacity's range.
  EXPECT_LE(det->kept_range(), r_cap + 1e-12);
  EXPECT_GT(det->kept_range(), r_cap - MarkerDetector::kRangeBin);
  std::uint32_t clustered = 0;
  for (const MarkerDetection& d : out) clustered += d.points;
  const auto nearer = static_cast<std::uint32_t>(
      std::count_if(ranges.begin(), ranges.end(), [&](double r) { return r < det->kept_range(); }));
  EXPECT_GE(clustered, nearer);
  EXPECT_LE(clustered, irbl::cap::kMaxMarkerPoints);
  // The 2 and 4 m markers are detected with every return; the 9 m one is left to the map.
  const auto found = [&](const Vec3& c, std::uint32_t* n) {
    for (const MarkerDetection& d : out) {
      if ((d.position - c).norm() < 0.3) {
        *n = d.points;
        return true;
      }
    }
    return false;
  };
  std::uint32_t n = 0;
  ASSERT_TRUE(found(centres[3], &n));
  EXPECT_EQ(n, 1600u);
  ASSERT_TRUE(found(centres[2], &n));
  EXPECT_EQ(n, 1600u);
  EXPECT_FALSE(found(centres[0], &n));
}

TEST(NeighbourTracker, MatchesFullMatrixKalmanFilter) {
  TrackerConfig cfg;
  NeighbourTracker tr(cfg);
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 0.08);
  FullKf kf;
  double ev2 = 0.0;
  int nv = 0;
  const double R = cfg.meas_sigma * cfg.meas_sigma;
  const double q = cfg.accel_noise * cfg.accel_noise;
  for (int k = 0; k < 300; ++k) {
    const double t = 0.1 * k + 0.013 * (k % 3);  // uneven steps
    const Vec3 truth(2.0 + 1.0 * t, -1.0 + 0.5 * t, 1.5);
    MarkerDetection d;
    d.position = truth + Vec3(N(rng), N(rng), N(rng));
    ASSERT_EQ(tr.update(t, std::span(&d, 1)), TrackerStatus::kOk);
    if (k == 0) {
      kf.x << d.position, Vec3::Zero();
      kf.P.setZero();
      kf.P.block<3, 3>(0, 0) = R * Eigen::Matrix3d::Identity();
      kf.P.block<3, 3>(3, 3) = cfg.init_vel_sigma * cfg.init_vel_sigma * Eigen::Matrix3d::Identity();
      kf.t = t;
    } else {
      kf.predict(t, q);
      kf.update(d.position, R);
    }
    ASSERT_EQ(tr.tracks().size(), 1u);
    const NeighbourTrack& track = tr.tracks()[0];
    ASSERT_LT((track.p - kf.x.head<3>()).norm(), 1e-9) << k;
    ASSERT_LT((track.v - kf.x.tail<3>()).norm(), 1e-9) << k;
    ASSERT_NEAR(track.P_pp, kf.P(0, 0), 1e-12);
    ASSERT_NEAR(track.P_vv, kf.P(3, 3), 1e-12);
    if (k >= 50) {
      ev2 += (track.v - Vec3(1.0, 0.5, 0.0)).squaredNorm();
      ++nv;
    }
  }
  // The filter's own steady-state velocity variance bounds the real error: the truth has no
  // acceleration and the noise (0.08) is below the assumed 0.1, so the model is pessimistic.
  const double bound = std::sqrt(3.0 * tr.tracks()[0].P_vv);
  std::printf("velocity RMS %.3f m/s, filter bound %.3f m/s\n", std::sqrt(ev2 / nv), bound);
  EXPECT_LT(std::sqrt(ev2 / nv), bound);
  NeighbourEstimates est;
  tr.estimates(30.0, &est);
  ASSERT_EQ(est.size(), 1u);
}

TEST(NeighbourTracker, LifeCycleFalsePositivesMissesAndCapacity) {
  TrackerConfig cfg;
  NeighbourTracker tr(cfg);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-15.0, 15.0);
  NeighbourEstimates est;
  int confirmed_false = 0;
  // Two real neighbours, detected in 80 % of frames; one isolated false positive per frame.
  for (int k = 0; k < 200; ++k) {
    const double t = 0.1 * k;
    MarkerDetections dets;
    if (rng() % 5 != 0) (void)dets.push_back({Vec3(t, 0, 2), Vec3::Zero(), 5, 0, 0});
    if (rng() % 5 != 0) (void)dets.push_back({Vec3(0, 5 - 0.5 * t, 2), Vec3::Zero(), 5, 0, 0});
    (void)dets.push_back({Vec3(U(rng), U(rng), U(rng)), Vec3::Zero(), 1, 0, 0});
    ASSERT_EQ(tr.update(t, dets.span()), TrackerStatus::kOk);
    tr.estimates(t, &est);
    for (const NeighbourEstimate& e : est) {
      const bool real = (e.position - Vec3(t, 0, 2)).norm() < 0.5 || (e.position - Vec3(0, 5 - 0.5 * t, 2)).norm() < 0.5;
      confirmed_false += real ? 0 : 1;
    }
    if (k > 10) {
      EXPECT_GE(est.size(), 2u) << "t = " << t;  // both real tracks survive 20 % misses
    }
  }
  EXPECT_EQ(confirmed_false, 0);
  // The neighbours vanish: the tracks coast, then die after max_coast_s.
  ASSERT_EQ(tr.update(20.5, {}), TrackerStatus::kOk);
  tr.estimates(20.5, &est);
  EXPECT_EQ(est.size(), 2u);
  ASSERT_EQ(tr.update(21.2, {}), TrackerStatus::kOk);
  EXPECT_TRUE(tr.tracks().empty());
  // Time going back and NaN detections are refused without damage.
  EXPECT_EQ(tr.update(10.0, {}), TrackerStatus::kBadInput);
  MarkerDetection bad;
  bad.position = Vec3(NAN, 0, 0);
  EXPECT_EQ(tr.update(21.3, std::span(&bad, 1)), TrackerStatus::kBadInput);
  EXPECT_TRUE(tr.tracks().empty());
}

// A full tracker keeps the nearest robots: oracle = sort every robot it has seen by range.
TEST(NeighbourTracker, FullKeepsTheNearestRobotsAndReportsTheNearestLeftOut) {
  constexpr std::size_t K = irbl::cap::kMaxNeighbours;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> J(-0.3, 0.3);
  // Robots on a 3 m lattice (outside each other's gate and birth exclusion), jittered so that no
  // two ranges tie; the sensor at the origin.
  std::vector<Vec3> cells;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -1; k <= 1; ++k)
        if (i != 0 || j != 0 || k != 0) cells.push_back(Vec3(3.0 * i + J(rng), 3.0 * j + J(rng), 3.0 * k + J(rng)));
  std::shuffle(cells.begin(), cells.end(), rng);
  ASSERT_GE(cells.size(), K + 40);
  const std::vector<Vec3> first(cells.begin(), cells.begin() + K);
  const std::vector<Vec3> newcomers(cells.begin() + K, cells.begin() + K + 40);
  const auto dets_of = [](const std::vector<Vec3>& ps) {
    std::vector<MarkerDetection> d;
    for (const Vec3& p : ps) d.push_back({p, p, 5, p.norm(), 0});
    return d;
  };
  NeighbourTracker tr;
  for (int f = 0; f < 3; ++f) {
    ASSERT_EQ(tr.update(0.1 * f, dets_of(first)), TrackerStatus::kOk);
  }
  ASSERT_EQ(tr.tracks().size(), K);
  EXPECT_EQ(tr.unseen_range(), 1e300);
  // Half of the first robots go undetected (their tracks coast); 40 new ones appear.
  std::vector<Vec3> seen(first.begin(), first.begin() + K / 2);
  seen.insert(seen.end(), newcomers.begin(), newcomers.end());
  std::shuffle(seen.begin(), seen.end(), rng);
  std::vector<MarkerDetection> frame = dets_of(seen);
  frame.resize(std::min(frame.size(), irbl::cap::kMaxMarkerDetections));  // one frame's worth
  ASSERT_EQ(tr.update(0.3, frame), TrackerStatus::kOverCapacity);
  // Oracle: the K nearest of every robot alive in the tracker or offered to it.
  std::vector<Vec3> pool = first;
  for (const MarkerDetection& d : frame) {
    if (std::find(first.begin(), first.end(), d.position) == first.end()) pool.push_back(d.position);
  }
  std::sort(pool.begin(), pool.end(), [](const Vec3& a, const Vec3& b) { return a.norm() < b.norm(); });
  ASSERT_GT(pool.size(), K);
  ASSERT_EQ(tr.tracks().size(), K);
  for (std::size_t i = 0; i < K; ++i) {
    const bool tracked = std::any_of(tr.tracks().begin(), tr.tracks().end(),
                                     [&](const NeighbourTrack& t) { return (t.p - pool[i]).norm() < 1e-9; });
    EXPECT_TRUE(tracked) << "robot " << i << " by range (" << pool[i].norm() << " m) has no track";
  }
  EXPECT_NEAR(tr.unseen_range(), pool[K].norm(), 1e-9);
  // More detections than one frame holds: the ones beyond are not tracked but their range counts.
  std::vector<MarkerDetection> flood = dets_of(cells);
  ASSERT_GT(flood.size(), irbl::cap::kMaxMarkerDetections);
  ASSERT_EQ(tr.update(0.4, flood), TrackerStatus::kOverCapacity);
  double nearest_ignored = 1e300;
  for (std::size_t i = irbl::cap::kMaxMarkerDetections; i < flood.size(); ++i) {
    nearest_ignored = std::min(nearest_ignored, flood[i].position.norm());
  }
  EXPECT_LE(tr.unseen_range(), nearest_ignored + 1e-9);
}

TEST(SensorCoverage, HidesASphereExactlyWhenItsConeLeavesTheWindow) {
  // Oracle: the elevations of 720 directions on the boundary of the cone the sphere subtends
  // (plus its axis): hidden when all lie below the window's bottom or all above its top.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double lo = -7.0 * std::numbers::pi / 180.0, hi = 52.0 * std::numbers::pi / 180.0;
  int hidden = 0, below = 0, partly = 0, checked = 0;
  for (int trial = 0; trial < 600; ++trial) {
    SensorCoverage cov;
    cov.origin = Vec3(U(rng), U(rng), 2.0 + U(rng));
    cov.q_ws = trial % 3 == 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()))  // inverted
                              : Eigen::Quaterniond(Eigen::AngleAxisd(U(rng), Vec3::UnitZ()));
    cov.elevation_min_rad = lo;
    cov.elevation_max_rad = hi;
    const Vec3 c = cov.origin + 4.0 * Vec3(U(rng), U(rng), U(rng));
    const double r = 0.2 + 0.3 * (U(rng) + 1.0);
    const Vec3 d = cov.q_ws.conjugate() * (c - cov.origin);  // sensor frame
    if (d.norm() <= r + 0.05) continue;
    const Vec3 w = d.normalized();
    const Vec3 u = w.unitOrthogonal(), v = w.cross(u);
    const double a = std::asin(r / d.norm());
    double emin = std::asin(w.z()), emax = emin;
    for (int k = 0; k < 720; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 720.0;
      const Vec3 q = std::cos(a) * w + std::sin(a) * (std::cos(phi) * u + std::sin(phi) * v);
      const double e = std::asin(std::clamp(q.z(), -1.0, 1.0));
      emin = std::min(emin, e);
      emax = std::max(emax, e);
    }
    if (std::abs(emax - lo) < 2e-3 || std::abs(emin - hi) < 2e-3) continue;  // on the edge: sampling too coarse
    const bool brute = emax < lo || emin > hi;
    EXPECT_EQ(cov.hides(c, r), brute) << "trial " << trial;
    // Blind coasting's wider test: the centre's elevation (the cone's axis) against the window
    // moved in by half the cone's half-angle; it holds every hidden sphere.
    const double axis = std::asin(std::clamp(w.z(), -1.0, 1.0));
    const HiddenSide side = axis - 0.5 * a < lo ? HiddenSide::kBelow : axis + 0.5 * a > hi ? HiddenSide::kAbove : HiddenSide::kNone;
    EXPECT_EQ(cov.out_of_window(c, r), side) << "trial " << trial;
    if (emax < lo) { EXPECT_EQ(side, HiddenSide::kBelow) << "trial " << trial; }
    if (emin > hi) { EXPECT_EQ(side, HiddenSide::kAbove) << "trial " << trial; }
    below += emax < lo;
    partly += !brute && side != HiddenSide::kNone;
    hidden += brute;
    ++checked;
  }
  EXPECT_GT(checked, 500);
  EXPECT_GT(hidden, 50);  // both outcomes exercised
  EXPECT_GT(below, 10);
  EXPECT_GT(hidden - below, 10);
  EXPECT_GT(partly, 10);  // partly out of view: coasts, though not hidden
  EXPECT_FALSE(SensorCoverage{}.hides(Vec3(0, 0, -5), 0.5));  // default: sees everything
}

TEST(NeighbourTracker, ATrackLostToTheBlindRegionHoldsItsPositionLonger) {
  // A MID-360 at 3 m sees -7..52 deg. A neighbour is tracked level with it, then sinks below
  // -7 deg and its detections stop (the real sensor cannot see it): the track holds its last
  // position (its velocity, fitted to partial views at the window's edge, is dropped) for
  // max_blind_coast_s instead of max_coast_s when that is on. A neighbour lost inside the window
  // dies as before.
  TrackerConfig blind_on;
  blind_on.max_blind_coast_s = 2.0;
  SensorCoverage cov;
  cov.origin = Vec3(0, 0, 3);
  cov.elevation_min_rad = -7.0 * std::numbers::pi / 180.0;
  cov.elevation_max_rad = 52.0 * std::numbers::pi / 180.0;
  const double r = 0.5;
  // (sinks, blind coasting on): the default config has it off, so a sunk track dies after 1 s too.
  for (const auto& [sinks, on] : {std::pair{true, true}, std::pair{false, true}, std::pair{true, false}}) {
    const TrackerConfig cfg = on ? blind_on : TrackerConfig{};
    NeighbourTracker tr(cfg);
    double t = 0.0;
    Vec3 last = Vec3::Zero();
    // 2 s level at 3 m range, then (when sinking) 1 s descending at 1.5 m/s.
    for (; t < 3.0 - 1e-9; t += 0.1) {
      last = Vec3(3.0, 0.0, 3.0 - (sinks && t > 2.0 ? 1.5 * (t - 2.0) : 0.0));
      MarkerDetection d{};
      d.position = last;
      ASSERT_EQ(tr.update(t, std::span(&d, 1), cov, r), TrackerStatus::kOk);
    }
    ASSERT_EQ(tr.tracks().size(), 1u);
    const bool hidden = cov.hides(last, r);
    EXPECT_EQ(hidden, sinks);  // 1.35 m below at 3 m range: the sphere's top edge at -15.5 deg
    NeighbourEstimates est;
    const double t_lost = t - 0.1;
    for (; t < t_lost + 6.0; t += 0.1) {
      ASSERT_EQ(tr.update(t, {}, cov, r), TrackerStatus::kOk);
      const double age = t - t_lost;
      const bool held = sinks && on;
      const double limit = held ? cfg.max_blind_coast_s : cfg.max_coast_s;
      if (age < limit - 0.05) {
        ASSERT_EQ(tr.tracks().size(), 1u) << "age " << age;
        tr.estimates(t, &est);
        ASSERT_EQ(est.size(), 1u);
        if (held && age > 0.15) {
          EXPECT_LT((est[0].position - last).norm(), 0.3) << "age " << age;  // held, not flown on at 1.5 m/s
          EXPECT_EQ(est[0].velocity.norm(), 0.0);
        }
        EXPECT_EQ(est[0].hidden, held ? HiddenSide::kBelow : HiddenSide::kNone) << "age " << age;
      } else if (age > limit + 0.05) {
        EXPECT_TRUE(tr.tracks().empty()) << "age " << age;
      }
    }
    EXPECT_TRUE(tr.tracks().empty());
  }
}

TEST(NeighbourTracker, ABlindTrackCanKeepItsHorizontalVelocity) {
  // The same sinking neighbour, now also crossing at 1 m/s in y. With
  // blind_coast_horizontal_velocity the held track flies on in y at the fitted speed and holds
  // its height (vertical velocity zeroed); without it, it holds still.
  SensorCoverage cov;
  cov.origin = Vec3(0, 0, 3);
  cov.elevation_min_rad = -7.0 * std::numbers::pi / 180.0;
  cov.elevation_max_rad = 52.0 * std::numbers::pi / 180.0;
  const double r = 0.5;
  for (const bool keep : {true, false}) {
    TrackerConfig cfg;
    cfg.max_blind_coast_s = 3.0;
    cfg.blind_coast_horizontal_velocity = keep;
    NeighbourTracker tr(cfg);
    double t = 0.0;
    Vec3 last = Vec3::Zero();
    for (; t < 3.0 - 1e-9; t += 0.1) {  // 3 s crossing, sinking at 1.5 m/s in the last second
      last = Vec3(3.0, -2.0 + 1.0 * t, 3.0 - (t > 2.0 ? 1.5 * (t - 2.0) : 0.0));
      MarkerDetection d{};
      d.position = last;
      ASSERT_EQ(tr.update(t, std::span(&d, 1), cov, r), TrackerStatus::kOk);
    }
    ASSERT_TRUE(cov.hides(last, r));
    const double t_lost = t - 0.1;
    NeighbourEstimates est;
    int checked = 0;
    for (; t < t_lost + 1.5; t += 0.1) {
      ASSERT_EQ(tr.update(t, {}, cov, r), TrackerStatus::kOk);
      const double age = t - t_lost;
      if (age < 0.15) continue;
      tr.estimates(t, &est);
      ASSERT_EQ(est.size(), 1u) << "age " << age;
      EXPECT_EQ(est[0].velocity.z(), 0.0);
      if (keep) {
        EXPECT_NEAR(est[0].velocity.y(), 1.0, 0.25) << "age " << age;
        EXPECT_NEAR(est[0].position.y(), last.y() + est[0].velocity.y() * age, 0.3) << "age " << age;
      } else {
        EXPECT_EQ(est[0].velocity.norm(), 0.0);
        EXPECT_LT((est[0].position - last).head<2>().norm(), 0.3) << "age " << age;
      }
      ++checked;
    }
    EXPECT_GT(checked, 10);
  }
}

// A robot lost 1 m under us, 1 m to the side: held max_blind_coast_s (2 s) as before, but kept
// up to max_blind_keep_s (6 s) while it stays within blind_keep_radius horizontally; once we have
// flown farther than that (and it is still hidden) the 2 s rule drops it.
TEST(NeighbourTracker, ABlindTrackIsKeptWhileWeStayNearIt) {
  const auto life = [](double keep_radius, double fly_away_at) {
    TrackerConfig cfg;
    cfg.max_blind_coast_s = 2.0;
    cfg.blind_keep_radius = keep_radius;
    cfg.max_blind_keep_s = 6.0;
    NeighbourTracker tr(cfg);
    SensorCoverage cov;
    cov.origin = Vec3(0, 0, 3);
    cov.elevation_min_rad = -7.0 * std::numbers::pi / 180.0;
    cov.elevation_max_rad = 52.0 * std::numbers::pi / 180.0;
    MarkerDetection d{};
    d.position = Vec3(1.0, 0.0, 2.0);
    double t = 0.0;
    for (; t < 0.55; t += 0.1) EXPECT_EQ(tr.update(t, std::span(&d, 1), cov, 0.3), TrackerStatus::kOk);
    const double lost = t - 0.1;
    for (; t < lost + 10.0; t += 0.1) {
      if (t > lost + fly_away_at) cov.origin.y() = 4.0;  // 4 m off sideways: still hidden (-13.6 deg)
      EXPECT_TRUE(cov.hides(d.position, 0.3));
      EXPECT_EQ(tr.update(t, {}, cov, 0.3), TrackerStatus::kOk);
      if (tr.tracks().empty()) return t - lost;
    }
    return 1e9;
  };
  EXPECT_NEAR(life(0.0, 99.0), 2.0, 0.15);   // off: the 2 s hold
  EXPECT_NEAR(life(0.5, 99.0), 2.0, 0.15);   // 1 m away is outside a 0.5 m radius
  EXPECT_NEAR(life(1.5, 99.0), 6.0, 0.15);   // kept while we stay near, up to the cap
  EXPECT_NEAR(life(1.5, 3.0), 3.0, 0.15);    // we left after 3 s: past 2 s, dropped at once
  EXPECT_NEAR(life(1.5, 1.0), 2.0, 0.15);    // left after 1 s: the 2 s hold as usual
}

TEST(Estimation, DetectAndTrackDoNotAllocate) {
  std::mt19937 rng(5);
  auto det = std::make_unique<MarkerDetector>();
  auto tr = std::make_unique<NeighbourTracker>();
  std::vector<std::vector<ScanPoint>> frames;
  for (int f = 0; f < 50; ++f) {
    auto a = sphere_returns(rng, Vec3::Zero(), Vec3(4.0 + 0.05 * f, 1.0, 0.5), 0.2, 8, 230.0);
    auto b = sphere_returns(rng, Vec3::Zero(), Vec3(-3.0, 2.0 - 0.05 * f, 0.0), 0.2, 5, 230.0);
    a.insert(a.end(), b.begin(), b.end());
    for (int k = 0; k < 500; ++k) a.push_back({Vec3(k * 0.01, 3.0, 1.0), 30.0, 0});
    frames.push_back(a);
  }
  MarkerDetections out;
  NeighbourEstimates est;
  irbl::test::AllocGuard guard;
  {
    irbl::test::EigenNoMallocScope no_malloc;
    for (int rep = 0; rep < 20; ++rep)
      for (int f = 0; f < 50; ++f) {
        const double t = 0.1 * (rep * 50 + f);
        (void)det->detect(frames[static_cast<std::size_t>(f)], Vec3::Zero(), &out);
        (void)tr->update(t, out.span());
        tr->estimates(t, &est);
      }
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(est.size(), 2u);
}

}  // namespace
