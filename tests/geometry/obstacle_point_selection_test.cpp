// Obstacle-point selection against a std::map / std::sort oracle: same crop, same voxel
// representatives (nearest point per voxel), same nearest-K, closest obstacle always kept.
#include "irbl/geometry/obstacle_point_selection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <tuple>
#include <vector>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::geom;

struct Oracle {
  std::vector<Vec3> kept;
  std::size_t outside = 0, merged = 0, far = 0;
};

Oracle oracle(const std::vector<Vec3>& cloud, const Vec3& c, double radius, double voxel, std::size_t k) {
  Oracle o;
  std::map<std::tuple<long, long, long>, Vec3> vox;
  std::vector<Vec3> reps;
  for (const Vec3& p : cloud) {
    if (!p.allFinite()) continue;
    if ((p - c).norm() > radius) {
      ++o.outside;
      continue;
    }
    if (voxel <= 0.0) {
      reps.push_back(p);
      continue;
    }
    const auto key = std::make_tuple(static_cast<long>(std::floor((p.x() - c.x()) / voxel)),
                                     static_cast<long>(std::floor((p.y() - c.y()) / voxel)),
                                     static_cast<long>(std::floor((p.z() - c.z()) / voxel)));
    auto it = vox.find(key);
    if (it == vox.end()) {
      vox.emplace(key, p);
    } else {
      ++o.merged;
      if ((p - c).squaredNorm() < (it->second - c).squaredNorm()) it->second = p;
    }
  }
  for (const auto& kv : vox) reps.push_back(kv.second);
  std::sort(reps.begin(), reps.end(), [&](const Vec3& a, const Vec3& b) { return (a - c).squaredNorm() < (b - c).squaredNorm(); });
  if (reps.size() > k) {
    o.far = reps.size() - k;
    reps.resize(k);
  }
  o.kept = reps;
  return o;
}

std::vector<Vec3> sorted_by_distance(const ObstaclePoints& pts, const Vec3& c) {
  std::vector<Vec3> v(pts.begin(), pts.end());
  std::sort(v.begin(), v.end(), [&](const Vec3& a, const Vec3& b) { return (a - c).squaredNorm() < (b - c).squaredNorm(); });
  return v;
}

TEST(ObstaclePointSelection, MatchesOracle) {
  std::mt19937 rng(61);
  auto sel = std::make_unique<ObstaclePointSelector>();
  auto out = std::make_unique<ObstaclePoints>();
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int trial = 0; trial < 6; ++trial) {
    const Vec3 c(0.3 * u(rng), 0.3 * u(rng), 0.1 * u(rng));
    const std::size_t n = trial < 3 ? 2000 : (trial < 5 ? 16000 : 6000);
    std::vector<Vec3> cloud;
    for (std::size_t i = 0; i < n; ++i) cloud.push_back(Vec3(u(rng), u(rng), 0.4 * u(rng)));
    cloud.push_back(Vec3(nan, 0, 0));
    const double voxel = trial % 3 == 0 ? 0.0 : (trial % 3 == 1 ? 0.1 : 0.4);
    const double radius = 5.4;
    PointSelectionResult res;
    ASSERT_EQ(sel->select(cloud, c, radius, voxel, *out, res), PointSelectionStatus::kOk);
    const Oracle o = oracle(cloud, c, radius, voxel, irbl::cap::kMaxObstaclePoints);
    EXPECT_EQ(res.non_finite, 1u);
    EXPECT_EQ(res.outside_ball, o.outside);
    EXPECT_EQ(res.merged_in_voxels, o.merged);
    EXPECT_EQ(res.dropped_far, o.far);
    ASSERT_EQ(res.kept, o.kept.size());
    ASSERT_EQ(out->size(), o.kept.size());
    EXPECT_EQ(sorted_by_distance(*out, c), o.kept) << "trial " << trial;
    // The closest valid input point is always kept.
    Vec3 closest = cloud[0];
    for (const Vec3& p : cloud)
      if (p.allFinite() && (p - c).norm() < (closest - c).norm()) closest = p;
    EXPECT_NE(std::find(out->begin(), out->end(), closest), out->end());
    EXPECT_EQ(res.input, cloud.size());
  }
}

TEST(ObstaclePointSelection, InvalidInput) {
  auto sel = std::make_unique<ObstaclePointSelector>();
  auto out = std::make_unique<ObstaclePoints>();
  std::vector<Vec3> cloud = {Vec3(1, 0, 0)};
  PointSelectionResult res;
  EXPECT_EQ(sel->select(cloud, Vec3(std::nan(""), 0, 0), 5.0, 0.1, *out, res), PointSelectionStatus::kInvalidInput);
  EXPECT_EQ(sel->select(cloud, Vec3::Zero(), -1.0, 0.1, *out, res), PointSelectionStatus::kInvalidInput);
  EXPECT_EQ(sel->select(cloud, Vec3::Zero(), 5.0, -0.1, *out, res), PointSelectionStatus::kInvalidInput);
  EXPECT_TRUE(out->empty());
  EXPECT_EQ(sel->select(cloud, Vec3::Zero(), 5.0, 0.1, *out, res), PointSelectionStatus::kOk);
  EXPECT_EQ(out->size(), 1u);
}

TEST(ObstaclePointSelection, NoHeap) {
  std::mt19937 rng(62);
  auto sel = std::make_unique<ObstaclePointSelector>();
  auto out = std::make_unique<ObstaclePoints>();
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 6000; ++i) cloud.push_back(Vec3(u(rng), u(rng), u(rng)));
  PointSelectionResult res;
  irbl::test::AllocGuard guard;
  irbl::test::EigenNoMallocScope no_malloc;
  std::size_t kept = 0;
  for (int i = 0; i < 30; ++i) {
    (void)sel->select(cloud, Vec3(0.01 * i, 0, 0), 5.4, 0.15, *out, res);
    kept += res.kept;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(kept, 0u);
}

}  // namespace
