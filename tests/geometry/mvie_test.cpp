// MVIE against closed forms: cube -> inscribed ball, box -> axis ellipsoid with half-axes = half
// sides (also rotated), simplex -> affine image of the regular simplex's in-ball (centre = centroid,
// vol(E)/vol(S) = pi / (6 sqrt 3)). Inscription is checked on sampled surface points.
#include "irbl/geometry/mvie.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <algorithm>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"
#include "geometry_test_util.hpp"

namespace {

using irbl::Mat3;
using irbl::Vec3;
using namespace irbl::geom;
using namespace irbl::geom::test;

// Largest signed distance of sampled surface points c + L u (|u| = 1) to the faces.
double sampled_violation(const std::vector<HalfSpace>& hs, const Ellipsoid& e, std::mt19937& rng, int n = 400) {
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Vec3 q = e.c + e.L * random_unit(rng);
    for (const HalfSpace& h : hs) worst = std::max(worst, h.signed_distance(q));
  }
  return worst;
}

Mat3 random_rotation(std::mt19937& rng) {
  const Eigen::Quaterniond q(Eigen::Vector4d(random_unit(rng).x(), random_unit(rng).y(), random_unit(rng).z(), 1.0).normalized());
  return q.toRotationMatrix();
}

TEST(Mvie, CubeGivesInscribedBall) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.3, 4.0);
  std::uniform_real_distribution<double> uc(-5.0, 5.0);
  for (int trial = 0; trial < 5; ++trial) {
    const double h = u(rng);
    const Vec3 c(uc(rng), uc(rng), uc(rng));
    const std::vector<HalfSpace> hs = random_polytope(rng, c, h, 0, 0, 0);
    Ellipsoid e;
    ASSERT_EQ(mvie(hs, e), MvieStatus::kOk);
    EXPECT_LT((e.c - c).norm(), 1e-3 * h);
    const Mat3 q = e.L * e.L.transpose();
    EXPECT_LT((q - h * h * Mat3::Identity()).norm(), 1e-2 * h * h);
    const double ball = 4.0 / 3.0 * std::numbers::pi * h * h * h;
    EXPECT_NEAR(e.volume() / ball, 1.0, 5e-3);
    EXPECT_LE(e.volume(), ball * (1.0 + 1e-9));  // never more than the optimum
    EXPECT_LE(sampled_violation(hs, e, rng), 1e-9);
    EXPECT_LE(ellipsoid_max_violation(hs, e), 1e-12);
  }
}

TEST(Mvie, RotatedBoxGivesHalfSideAxes) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.2, 3.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec3 half(u(rng), u(rng), u(rng));
    const Mat3 r = random_rotation(rng);
    const Vec3 c(u(rng), -u(rng), u(rng));
    std::vector<HalfSpace> hs;
    for (int a = 0; a < 3; ++a) {
      hs.push_back(make_face(r.col(a), r.col(a).dot(c) + half[a]));
      hs.push_back(make_face(-r.col(a), -r.col(a).dot(c) + half[a]));
    }
    Ellipsoid e;
    ASSERT_EQ(mvie(hs, e), MvieStatus::kOk);
    const Mat3 q_expected = r * half.cwiseAbs2().asDiagonal() * r.transpose();
    const Mat3 q = e.L * e.L.transpose();
    EXPECT_LT((q - q_expected).norm(), 1e-2 * half.squaredNorm()) << "trial " << trial;
    EXPECT_LT((e.c - c).norm(), 2e-3 * half.maxCoeff());
    const double vol = 4.0 / 3.0 * std::numbers::pi * half.prod();
    EXPECT_NEAR(e.volume() / vol, 1.0, 5e-3);
    EXPECT_LE(sampled_violation(hs, e, rng), 1e-9);
  }
}

TEST(Mvie, RandomSimplexMatchesAffineInBall) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const double ratio = std::numbers::pi / (6.0 * std::sqrt(3.0));
  for (int trial = 0; trial < 8; ++trial) {
    Vec3 v[4];
    for (Vec3& p : v) p = Vec3(u(rng), u(rng), u(rng));
    Mat3 edges;
    edges << v[1] - v[0], v[2] - v[0], v[3] - v[0];
    const double vol_s = std::abs(edges.determinant()) / 6.0;
    if (vol_s < 0.3) continue;  // skip slivers
    const Vec3 centroid = 0.25 * (v[0] + v[1] + v[2] + v[3]);
    std::vector<HalfSpace> hs;
    for (int f = 0; f < 4; ++f) {
      const Vec3& a = v[(f + 1) % 4];
      const Vec3& b = v[(f + 2) % 4];
      const Vec3& c = v[(f + 3) % 4];
      Vec3 n = (b - a).cross(c - a);
      if (n.dot(v[f] - a) > 0.0) n = -n;  // outward: away from the opposite vertex
      hs.push_back(make_face(n, n.dot(a)));
    }
    Ellipsoid e;
    ASSERT_EQ(mvie(hs, e), MvieStatus::kOk);
    EXPECT_NEAR(e.volume() / vol_s, ratio, 0.005 * ratio) << "trial " << trial;
    EXPECT_LT((e.c - centroid).norm(), 0.02 * std::cbrt(vol_s)) << "trial " << trial;
    EXPECT_LE(sampled_violation(hs, e, rng), 1e-9);
  }
}

TEST(Mvie, EarlyStopIsStillInscribed) {
  std::mt19937 rng(4);
  const std::vector<HalfSpace> hs = random_polytope(rng, Vec3(1, 0, 0), 1.0, 15, 0.3, 1.2);
  MvieParams p;
  p.max_newton_steps = 3;
  Ellipsoid e;
  MvieInfo info;
  EXPECT_EQ(mvie(hs, e, p, nullptr, &info), MvieStatus::kNotConverged);
  EXPECT_EQ(info.newton_steps, 3u);
  EXPECT_LE(sampled_violation(hs, e, rng), 1e-9);
  Ellipsoid full;
  ASSERT_EQ(mvie(hs, full), MvieStatus::kOk);
  EXPECT_LE(e.volume(), full.volume() * (1.0 + 1e-3));
  // A warm start from the optimum converges to the same volume.
  Ellipsoid warm;
  ASSERT_EQ(mvie(hs, warm, MvieParams{}, &full), MvieStatus::kOk);
  EXPECT_NEAR(warm.volume() / full.volume(), 1.0, 2e-3);
}

TEST(Mvie, BadInputsAreTyped) {
  Ellipsoid e;
  e.c = Vec3(7, 7, 7);
  std::mt19937 rng(5);
  std::vector<HalfSpace> hs = random_polytope(rng, Vec3::Zero(), 1.0, 0, 0, 0);
  std::vector<HalfSpace> nan = hs;
  nan[2].d = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mvie(nan, e), MvieStatus::kInvalidInput);
  EXPECT_EQ(mvie(std::vector<HalfSpace>{}, e), MvieStatus::kInvalidInput);
  std::vector<HalfSpace> unbounded(hs.begin(), hs.begin() + 3);
  EXPECT_EQ(mvie(unbounded, e), MvieStatus::kInvalidInput);
  std::vector<HalfSpace> empty = hs;
  empty.push_back(make_face(Vec3::UnitX(), -5.0));
  EXPECT_EQ(mvie(empty, e), MvieStatus::kInfeasible);
  EXPECT_EQ(e.c, Vec3(7, 7, 7));  // untouched
}

TEST(Mvie, NoHeapAndNoEigenMalloc) {
  std::mt19937 rng(6);
  const std::vector<HalfSpace> hs = random_polytope(rng, Vec3::Zero(), 1.0, 20, 0.3, 1.0);
  Polytope p;
  for (const HalfSpace& h : hs) ASSERT_EQ(p.add(h), irbl::ContainerStatus::kOk);
  irbl::test::AllocGuard guard;
  irbl::test::EigenNoMallocScope no_malloc;
  double acc = 0.0;
  for (int i = 0; i < 20; ++i) {
    Ellipsoid e;
    if (mvie(p, e) == MvieStatus::kOk) acc += e.volume();
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(acc, 0.0);
}

}  // namespace
