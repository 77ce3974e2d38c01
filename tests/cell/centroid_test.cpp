// c_B against a brute-force sum over a much finer grid; c_S (ball_centroid) against brute-force
// sampling of the ball / disc.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "irbl/cell/ball_centroid.hpp"
#include "irbl/cell/cell_samples.hpp"
#include "irbl/cell/density_centroid.hpp"
#include "test_regions.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::cell;

// The points of a fine lattice (offset from the sampler's grid) inside the region.
std::vector<Vec3> fine_points(const CellRegion& region, double h) {
  std::vector<Vec3> pts;
  const int n = static_cast<int>(region.radius / h) + 1;
  const Vec3 off(0.37 * h, 0.21 * h, 0.53 * h);
  for (int k = region.planar ? 0 : -n; k <= (region.planar ? 0 : n); ++k) {
    for (int j = -n; j <= n; ++j) {
      for (int i = -n; i <= n; ++i) {
        Vec3 q = region.center + off + h * Vec3(i, j, k);
        if (region.planar) q.z() = region.center.z();
        if (region.contains(q, 0.0)) pts.push_back(q);
      }
    }
  }
  return pts;
}

Vec3 brute_centroid(const std::vector<Vec3>& pts, const Vec3& p_bar, double beta) {
  double sw = 0.0;
  double sx = 0.0, sy = 0.0, sz = 0.0;
  for (const Vec3& q : pts) {
    const double w = std::exp(-(q - p_bar).norm() / beta);
    sw += w;
    sx += w * q.x();
    sy += w * q.y();
    sz += w * q.z();
  }
  return Vec3(sx, sy, sz) / sw;
}

// Error bound: both are Riemann sums of the same integral; their difference is dominated by the
// boundary layer (lattice cells cut by dB), O(h). We assert ||c_h - c_fine|| <= 0.5 h with the
// sampler's h = 0.2 and a 5x finer, offset lattice (0.04; 0.02 in the planar case: 10x).
TEST(DensityCentroid, MatchesFineGridSum) {
  std::mt19937 rng(8);
  auto samples = std::make_unique<CellSamples>();
  auto sep = std::make_unique<SeparatingHalfSpaces>();
  auto dist = std::make_unique<SampleDistances>();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int done = 0;
  for (int trial = 0; trial < 4; ++trial) {
    test::RandomCell cell;
    if (!test::make_random_cell(rng, 1.0, 3, 20, trial % 4 == 1, *sep, cell)) continue;
    const double h = 0.2;
    if (samples->build(cell.region, h, 0) != SampleStatus::kOk || samples->size() < 50) continue;
    const std::vector<Vec3> fine = fine_points(cell.region, cell.region.planar ? 0.02 : 0.04);
    for (double beta : {0.3, 1.0, 5.0}) {
      const Vec3 p_bar = cell.region.center + Vec3(u(rng), u(rng), u(rng)) * 3.0;
      dist->compute(samples->points(), p_bar);
      const Vec3 c = density_centroid(samples->points(), *dist, beta);
      const Vec3 ref = brute_centroid(fine, p_bar, beta);
      EXPECT_LT((c - ref).norm(), 0.5 * h) << "trial " << trial << " beta " << beta;
      EXPECT_TRUE(cell.region.contains(c, 1e-9));
    }
    ++done;
  }
  EXPECT_GE(done, 2);
}

TEST(DensityCentroid, SmallBetaGoesToNearestSampleWithoutUnderflow) {
  CellRegion region;
  region.center = Vec3::Zero();
  region.radius = 1.0;
  auto samples = std::make_unique<CellSamples>();
  ASSERT_EQ(samples->build(region, 0.1, 0), SampleStatus::kOk);
  auto dist = std::make_unique<SampleDistances>();
  const Vec3 p_bar(100.0, 0.0, 0.0);  // exp(-99/1e-3) underflows without the r_min shift
  dist->compute(samples->points(), p_bar);
  const Vec3 c = density_centroid(samples->points(), *dist, 1e-3);
  EXPECT_TRUE(c.allFinite());
  EXPECT_NEAR(c.x(), 1.0, 0.11);
  EXPECT_NEAR(c.y(), 0.0, 1e-9);
}

Vec3 brute_ball_centroid(const Vec3& p, double r, const Vec3& p_bar, double beta, bool planar, double h) {
  const int n = static_cast<int>(r / h) + 1;
  double sw = 0.0;
  Vec3 s = Vec3::Zero();
  for (int k = planar ? 0 : -n; k <= (planar ? 0 : n); ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const Vec3 d = h * Vec3(i + 0.5, j + 0.5, planar ? 0.0 : k + 0.5);
        if (d.norm() >= r) continue;
        const Vec3 q = p + d;
        Vec3 pb = p_bar;
        if (planar) pb.z() = p.z();
        const double w = std::exp(-(q - pb).norm() / beta);
        sw += w;
        s += w * q;
      }
  return s / sw;
}

TEST(BallCentroid, MatchesBruteForce3D) {
  const Vec3 p(0.5, -1.0, 2.0);
  const double r = 1.0;
  const double h = 0.04;
  struct Case {
    Vec3 p_bar;
    double beta;
  } cases[] = {{p + Vec3(4, 1, 0), 0.5},
               {p + Vec3(0.5, 0.2, -0.3), 0.3},
               {p + Vec3(0, 0, 1.1), 2.0},
               {p + Vec3(3, -3, 1), 0.1},
               {p + Vec3(0.2, 0, 0), 10.0}};
  for (const auto& c : cases) {
    const Vec3 got = ball_centroid(p, r, c.p_bar, c.beta, false);
    const Vec3 ref = brute_ball_centroid(p, r, c.p_bar, c.beta, false, h);
    EXPECT_LT((got - ref).norm(), 0.01) << "beta " << c.beta;
    // On the axis p -> p_bar (the symmetry the quadrature relies on).
    const Vec3 axis = (c.p_bar - p).normalized();
    EXPECT_LT(((got - p) - axis * axis.dot(got - p)).norm(), 1e-9);
  }
  EXPECT_LT((ball_centroid(p, r, p, 0.5, false) - p).norm(), 1e-12);  // symmetric: c_S = p
}

TEST(BallCentroid, MatchesBruteForce2D) {
  const Vec3 p(0.5, -1.0, 2.0);
  const double r = 2.0;
  for (const auto& [pb, beta] :
       {std::pair{Vec3(5, 1, 7), 0.5}, std::pair{Vec3(1.0, -0.5, 2.0), 0.4}, std::pair{Vec3(-3, 2, 2), 3.0}}) {
    const Vec3 got = ball_centroid(p, r, pb, beta, true);
    const Vec3 ref = brute_ball_centroid(p, r, pb, beta, true, 0.02);
    EXPECT_LT((got - ref).norm(), 0.005) << "beta " << beta;
    EXPECT_DOUBLE_EQ(got.z(), p.z());
  }
}

}  // namespace
