// Our MVIE against the NLopt (SLSQP) reference on random polytopes: volume within 1 %, both
// inscribed (sampled surface points against every face).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "geometry_test_util.hpp"
#include "irbl/geometry/mvie.hpp"
#include "irbl/reference/mvie_nlopt.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::geom;
using namespace irbl::geom::test;

double sampled_violation(const std::vector<HalfSpace>& hs, const Ellipsoid& e, std::mt19937& rng) {
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 500; ++i) {
    const Vec3 q = e.c + e.L * random_unit(rng);
    for (const HalfSpace& h : hs) worst = std::max(worst, h.signed_distance(q));
  }
  return worst;
}

void compare(const std::vector<HalfSpace>& hs, std::mt19937& rng, const char* what, int trial) {
  Ellipsoid ours;
  ASSERT_EQ(mvie(hs, ours), MvieStatus::kOk) << what << " " << trial;
  const irbl::reference::MvieNloptResult ref = irbl::reference::mvie_nlopt(hs);
  ASSERT_TRUE(ref.ok) << what << " " << trial << " nlopt code " << ref.nlopt_code;
  EXPECT_NEAR(ours.volume() / ref.ellipsoid.volume(), 1.0, 0.01) << what << " " << trial;
  EXPECT_LE(sampled_violation(hs, ours, rng), 1e-9) << what << " " << trial;
  EXPECT_LE(sampled_violation(hs, ref.ellipsoid, rng), 1e-6) << what << " " << trial;
  // Same ellipsoid (the MVIE is unique): centres agree to a fraction of its size.
  EXPECT_LT((ours.c - ref.ellipsoid.c).norm(), 0.05 * std::cbrt(ref.ellipsoid.L.diagonal().prod())) << what;
}

TEST(MvieVsNlopt, RandomPolytopes) {
  std::mt19937 rng(101);
  std::uniform_real_distribution<double> uc(-4.0, 4.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 c(uc(rng), uc(rng), uc(rng));
    const int extra = 4 + static_cast<int>(rng() % 30);
    compare(random_polytope(rng, c, 2.0 + 0.1 * trial, extra, 0.2, 2.5), rng, "random", trial);
  }
}

TEST(MvieVsNlopt, ElongatedPolytopes) {
  // Corridors: thin in two directions, long in one (the shapes CIRI produces between trunks).
  std::mt19937 rng(202);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<HalfSpace> hs = random_polytope(rng, Vec3::Zero(), 5.0, 0, 0, 0);
    const Vec3 axis = random_unit(rng);
    for (int k = 0; k < 8; ++k) {
      Vec3 n = random_unit(rng);
      n -= 0.9 * n.dot(axis) * axis;  // mostly orthogonal to the axis
      hs.push_back(make_face(n, u(rng) * n.norm()));
    }
    compare(hs, rng, "elongated", trial);
  }
}

}  // namespace
