// Seidel LP, Chebyshev centre and redundant-face removal against brute-force vertex enumeration.
#include "irbl/geometry/seidel_lp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"
#include "geometry_test_util.hpp"

namespace {

using irbl::Vec3;
using irbl::Vec4;
using namespace irbl::geom;
using namespace irbl::geom::test;

TEST(SeidelLp, MatchesVertexEnumerationOnRandomPolytopes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uc(-3.0, 3.0);
  int infeasible_seen = 0;
  int feasible_seen = 0;
  for (int trial = 0; trial < 70; ++trial) {
    const Vec3 center(uc(rng), uc(rng), uc(rng));
    // Offsets may be negative: some problems are empty.
    const int extra = 3 + static_cast<int>(rng() % 10);
    std::vector<HalfSpace> hs = random_polytope(rng, center, 2.0, extra, -0.6, 1.5);
    std::shuffle(hs.begin(), hs.end(), rng);
    const std::vector<Vec3> verts = brute_vertices(hs);
    const Vec3 c = random_unit(rng);
    Vec3 x = Vec3::Zero();
    const LpStatus s = solve_lp3(c, hs, x, static_cast<std::uint64_t>(trial + 1));
    if (verts.empty()) {
      ++infeasible_seen;
      EXPECT_EQ(s, LpStatus::kInfeasible) << "trial " << trial;
      continue;
    }
    ++feasible_seen;
    ASSERT_EQ(s, LpStatus::kOptimal) << "trial " << trial;
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& v : verts) best = std::min(best, c.dot(v));
    EXPECT_NEAR(c.dot(x), best, 1e-7) << "trial " << trial;
    EXPECT_TRUE(contains_all(hs, x, 1e-7)) << "trial " << trial;
  }
  EXPECT_GT(infeasible_seen, 3);
  EXPECT_GT(feasible_seen, 20);
}

TEST(SeidelLp, DeterministicForSeedAndSeedIndependentOptimum) {
  std::mt19937 rng(11);
  const std::vector<HalfSpace> hs = random_polytope(rng, Vec3(0.5, -1, 2), 1.0, 20, 0.3, 1.0);
  const Vec3 c = random_unit(rng);
  Vec3 x1, x2, x3;
  ASSERT_EQ(solve_lp3(c, hs, x1, 5), LpStatus::kOptimal);
  ASSERT_EQ(solve_lp3(c, hs, x2, 5), LpStatus::kOptimal);
  ASSERT_EQ(solve_lp3(c, hs, x3, 99), LpStatus::kOptimal);
  EXPECT_EQ(x1, x2);
  EXPECT_NEAR(c.dot(x1), c.dot(x3), 1e-9);
}

TEST(SeidelLp, OpposedFacesAreInfeasible) {
  std::vector<HalfSpace> hs = {make_face(Vec3(1, 1, 0), -1.0), make_face(Vec3(-1, -1, 0), -1.0)};
  Vec3 x = Vec3::Constant(42.0);
  EXPECT_EQ(solve_lp3(Vec3::UnitZ(), hs, x), LpStatus::kInfeasible);
  EXPECT_EQ(x, Vec3::Constant(42.0));  // untouched
}

TEST(SeidelLp, UnboundedAndInvalidInput) {
  std::vector<HalfSpace> hs = {make_face(Vec3(0, 0, 1), 1.0)};
  Vec3 x;
  EXPECT_EQ(solve_lp3(Vec3::UnitZ(), hs, x), LpStatus::kUnbounded);  // min z with only z <= 1
  EXPECT_EQ(solve_lp3(-Vec3::UnitZ(), hs, x), LpStatus::kUnbounded);  // x, y free: on the LP box
  hs[0].d = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve_lp3(Vec3::UnitZ(), hs, x), LpStatus::kInvalidInput);
  std::vector<HalfSpace> many(irbl::cap::kMaxLpConstraints + 1, make_face(Vec3::UnitX(), 1.0));
  EXPECT_EQ(solve_lp3(Vec3::UnitZ(), many, x), LpStatus::kInvalidInput);
  std::vector<HalfSpace> zero = {HalfSpace{Vec3::Zero(), 1.0}};
  EXPECT_EQ(solve_lp3(Vec3::UnitZ(), zero, x), LpStatus::kInvalidInput);
}

TEST(SeidelLp, Lp4MatchesEnumeration) {
  // min c.y over a random bounded 4D polytope (a 4D box plus random faces).
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    std::vector<HalfSpace4> hs;
    for (int a = 0; a < 4; ++a) {
      HalfSpace4 up{Vec4::Unit(a), 1.0};
      HalfSpace4 down{-Vec4::Unit(a), 1.0};
      hs.push_back(up);
      hs.push_back(down);
    }
    for (int i = 0; i < 8; ++i) {
      Vec4 a(g(rng), g(rng), g(rng), g(rng));
      a.normalize();
      hs.push_back({a, 0.3 + 0.5 * std::abs(g(rng))});
    }
    const Vec4 c = Vec4(g(rng), g(rng), g(rng), g(rng)).normalized();
    Vec4 y;
    ASSERT_EQ(solve_lp4(c, hs, y, static_cast<std::uint64_t>(trial + 3)), LpStatus::kOptimal);
    double best = std::numeric_limits<double>::infinity();
    const std::size_t n = hs.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        for (std::size_t k = j + 1; k < n; ++k)
          for (std::size_t l = k + 1; l < n; ++l) {
            Eigen::Matrix4d a;
            a << hs[i].a.transpose(), hs[j].a.transpose(), hs[k].a.transpose(), hs[l].a.transpose();
            if (std::abs(a.determinant()) < 1e-10) continue;
            const Vec4 v = a.fullPivLu().solve(Vec4(hs[i].b, hs[j].b, hs[k].b, hs[l].b));
            bool ok = true;
            for (const HalfSpace4& h : hs) ok = ok && h.a.dot(v) <= h.b + 1e-9;
            if (ok) best = std::min(best, c.dot(v));
          }
    EXPECT_NEAR(c.dot(y), best, 1e-7) << "trial " << trial;
  }
}

TEST(ChebyshevCenter, BoxesHaveKnownCentres) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.2, 3.0);
  std::uniform_real_distribution<double> uc(-5.0, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    // Cube: the centre is unique; box: the radius is the smallest half-side.
    const Vec3 c(uc(rng), uc(rng), uc(rng));
    const double h = u(rng);
    Polytope cube;
    ASSERT_EQ(cube.add_box(c - Vec3::Constant(h), c + Vec3::Constant(h)), irbl::ContainerStatus::kOk);
    Vec3 center;
    double r = 0.0;
    ASSERT_EQ(chebyshev_center(cube, center, r), LpStatus::kOptimal);
    EXPECT_NEAR(r, h, 1e-9);
    EXPECT_LT((center - c).norm(), 1e-8);
    const Vec3 half(u(rng), u(rng), u(rng));
    Polytope box;
    ASSERT_EQ(box.add_box(c - half, c + half), irbl::ContainerStatus::kOk);
    ASSERT_EQ(chebyshev_center(box, center, r), LpStatus::kOptimal);
    EXPECT_NEAR(r, half.minCoeff(), 1e-9);
    EXPECT_TRUE(box.contains(center, 1e-9));
    EXPECT_LE(box.max_violation(center), -r + 1e-9);
  }
}

TEST(ChebyshevCenter, MatchesBruteForceRadius) {
  // Brute force: the deepest point is a vertex of the 4D (x, r) polytope; enumerate them.
  std::mt19937 rng(17);
  for (int trial = 0; trial < 15; ++trial) {
    const std::vector<HalfSpace> hs = random_polytope(rng, Vec3(1, 2, 3), 1.5, 6, 0.2, 1.2);
    Vec3 center;
    double r = 0.0;
    ASSERT_EQ(chebyshev_center(hs, center, r), LpStatus::kOptimal);
    double best = -1.0;
    const std::size_t n = hs.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        for (std::size_t k = j + 1; k < n; ++k)
          for (std::size_t l = k + 1; l < n; ++l) {
            Eigen::Matrix4d a;
            const std::size_t idx[4] = {i, j, k, l};
            Vec4 b;
            for (int q = 0; q < 4; ++q) {
              a.row(q) << hs[idx[q]].n.transpose(), 1.0;
              b[q] = hs[idx[q]].d;
            }
            if (std::abs(a.determinant()) < 1e-10) continue;
            const Vec4 v = a.fullPivLu().solve(b);
            bool ok = true;
            for (const HalfSpace& h : hs) ok = ok && h.n.dot(v.head<3>()) + v[3] <= h.d + 1e-9;
            if (ok) best = std::max(best, v[3]);
          }
    EXPECT_NEAR(r, best, 1e-7) << "trial " << trial;
    EXPECT_LE(-r, 0.0);
    for (const HalfSpace& h : hs) EXPECT_LE(h.signed_distance(center), -r + 1e-7);
  }
}

TEST(ChebyshevCenter, EmptyAndFlatAreInfeasible) {
  std::mt19937 rng(1);
  std::vector<HalfSpace> hs = random_polytope(rng, Vec3::Zero(), 1.0, 0, 0, 0);
  hs.push_back(make_face(Vec3::UnitX(), -2.0));  // x <= -2 with x >= -1: empty
  Vec3 c;
  double r = 0.0;
  EXPECT_EQ(chebyshev_center(hs, c, r), LpStatus::kInfeasible);
  hs.pop_back();
  hs.push_back(make_face(Vec3::UnitX(), -1.0));  // x in [-1, -1]: flat
  EXPECT_EQ(chebyshev_center(hs, c, r), LpStatus::kInfeasible);
}

TEST(RedundantFaces, KeepsTheSameSetAndOnlyFacetsThatTouchVertices) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> us(-2.0, 2.0);
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<HalfSpace> hs = random_polytope(rng, Vec3::Zero(), 1.0, 12, 0.4, 1.6);
    // Add obviously redundant copies: shifted outward and exact duplicates.
    for (int k = 0; k < 4; ++k) {
      HalfSpace h = hs[rng() % hs.size()];
      if (k % 2 == 0) h.d += 0.3;
      hs.push_back(h);
    }
    std::shuffle(hs.begin(), hs.end(), rng);
    Polytope p;
    for (const HalfSpace& h : hs) ASSERT_EQ(p.add(h), irbl::ContainerStatus::kOk);
    std::size_t removed = 0;
    ASSERT_EQ(remove_redundant_faces(p, &removed), RedundancyStatus::kOk);
    EXPECT_EQ(p.size() + removed, hs.size());
    // Oracle 1: sampled membership is identical.
    for (int s = 0; s < 1000; ++s) {
      const Vec3 q(us(rng), us(rng), us(rng));
      const bool a = contains_all(hs, q);
      const double margin = std::abs(p.max_violation(q));
      if (margin < 1e-9) continue;
      EXPECT_EQ(a, p.contains(q)) << "trial " << trial;
    }
    // Oracle 2: a kept face holds >= 3 polytope vertices (a facet); the number of such faces of
    // the original set, counted by brute force (duplicates once), equals the kept count.
    const std::vector<Vec3> verts = brute_vertices(hs);
    std::vector<HalfSpace> facets;
    for (const HalfSpace& h : hs) {
      int on = 0;
      for (const Vec3& v : verts) on += std::abs(h.signed_distance(v)) < 1e-7 ? 1 : 0;
      if (on < 3) continue;
      bool dup = false;
      for (const HalfSpace& f : facets) dup = dup || ((f.n - h.n).norm() < 1e-12 && std::abs(f.d - h.d) < 1e-12);
      if (!dup) facets.push_back(h);
    }
    EXPECT_EQ(p.size(), facets.size()) << "trial " << trial;
  }
}

TEST(RedundantFaces, EmptyPolytopeIsLeftAlone) {
  Polytope p;
  ASSERT_EQ(p.add_box(Vec3::Constant(-1), Vec3::Constant(1)), irbl::ContainerStatus::kOk);
  ASSERT_EQ(p.add(make_face(Vec3::UnitX(), -3.0)), irbl::ContainerStatus::kOk);
  const std::size_t before = p.size();
  EXPECT_EQ(remove_redundant_faces(p), RedundancyStatus::kEmpty);
  EXPECT_EQ(p.size(), before);
}

TEST(SeidelLp, NoHeapAndNoEigenMalloc) {
  std::mt19937 rng(29);
  const std::vector<HalfSpace> hs = random_polytope(rng, Vec3::Zero(), 1.0, 30, 0.3, 1.0);
  Polytope p;
  for (const HalfSpace& h : hs) ASSERT_EQ(p.add(h), irbl::ContainerStatus::kOk);
  irbl::test::AllocGuard guard;
  irbl::test::EigenNoMallocScope no_malloc;
  double acc = 0.0;
  for (int i = 0; i < 100; ++i) {
    Vec3 x;
    const Vec3 c(std::cos(i * 0.1), std::sin(i * 0.1), 0.3);
    if (solve_lp3(c, hs, x, static_cast<std::uint64_t>(i + 1)) == LpStatus::kOptimal) acc += x[0];
    Vec3 cc;
    double r = 0.0;
    if (chebyshev_center(p, cc, r) == LpStatus::kOptimal) acc += r;
  }
  Polytope q = p;
  (void)remove_redundant_faces(q);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(acc));
}

}  // namespace
