// CWVD (eqs. 1-3) against the paper's own 1-D reading and brute-force sampling.
#include "irbl/cell/cwvd.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using irbl::Vec3;
using irbl::cell::cwvd_halfspace;
using irbl::cell::CwvdStatus;
using irbl::geom::HalfSpace;

// Literal eqs. (1)-(3), unnormalised, as an independent oracle of membership.
bool in_a_literal(const Vec3& q, const Vec3& pi, const Vec3& pj, double big_delta, double eps) {
  const Vec3 u_ij = (pj - pi).normalized();
  const Vec3 pti = pi + big_delta * u_ij;
  const Vec3 ptj = pj + big_delta * (pi - pj).normalized();
  const Vec3 n = ptj - pti;
  const Vec3 a = pti + eps * n;
  if ((pti - pi).norm() <= (ptj - pi).norm()) return n.dot(q - a) <= 0.0;  // H1
  return n.dot(q - ptj) > 0.0;                                             // H2
}

TEST(Cwvd, OneDimensionalFarApartIsTheMidpoint) {
  for (double d : {0.9, 1.0, 2.5, 7.0}) {  // Delta = 0.4: d > 2 Delta
    HalfSpace h;
    ASSERT_EQ(cwvd_halfspace(Vec3::Zero(), 0.2, Vec3(d, 0, 0), 0.2, 0.5, &h), CwvdStatus::kOk);
    EXPECT_NEAR(h.n.x(), 1.0, 1e-15);
    EXPECT_NEAR(h.d, d / 2.0, 1e-12) << "d=" << d;
  }
}

TEST(Cwvd, OneDimensionalCloseBoundaryIsDeltaFromNeighbour) {
  for (double d : {0.45, 0.6, 0.79}) {  // Delta = 0.4 <= d < 2 Delta
    HalfSpace h;
    ASSERT_EQ(cwvd_halfspace(Vec3::Zero(), 0.2, Vec3(d, 0, 0), 0.2, 0.5, &h), CwvdStatus::kOk);
    EXPECT_NEAR(d - h.d, 0.4, 1e-12) << "d=" << d;
  }
  HalfSpace h;
  EXPECT_EQ(cwvd_halfspace(Vec3::Zero(), 0.2, Vec3(0.3, 0, 0), 0.2, 0.5, &h), CwvdStatus::kInsideDelta);
  EXPECT_EQ(cwvd_halfspace(Vec3::Zero(), 0.2, Vec3::Zero(), 0.2, 0.5, &h), CwvdStatus::kCoincident);
  EXPECT_EQ(cwvd_halfspace(Vec3::Zero(), 0.2, Vec3(NAN, 0, 0), 0.2, 0.5, &h), CwvdStatus::kInvalidInput);
}

TEST(Cwvd, MatchesLiteralEquationsOnRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_real_distribution<double> rad(0.1, 0.6);
  for (int pair = 0; pair < 150; ++pair) {
    const Vec3 pi(u(rng), u(rng), u(rng));
    const Vec3 pj(u(rng), u(rng), u(rng));
    const double di = rad(rng);
    const double dj = rad(rng);
    for (double eps : {0.0, 0.25, 0.5}) {
      HalfSpace h;
      if (cwvd_halfspace(pi, di, pj, dj, eps, &h) == CwvdStatus::kCoincident) continue;
      if (std::abs((pj - pi).norm() - 2.0 * (di + dj)) < 1e-6) continue;  // literal H1 degenerates (n = 0)
      for (int k = 0; k < 50; ++k) {
        const Vec3 q(u(rng), u(rng), u(rng));
        if (std::abs(h.signed_distance(q)) < 1e-9) continue;
        ASSERT_EQ(h.contains(q), in_a_literal(q, pi, pj, di + dj, eps)) << "pair " << pair;
      }
    }
  }
}

// Two robots computing their cells from each other's positions: disjoint, and (for d >= Delta)
// every point of A_i at least Delta from p_j (implementation-notes.md; the paper's Fig. 3).
TEST(Cwvd, RandomPairsAreDisjointAndKeepDelta) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::uniform_real_distribution<double> rad(0.1, 0.5);
  int checked = 0;
  for (int pair = 0; pair < 200; ++pair) {
    const Vec3 pi(u(rng), u(rng), u(rng));
    const Vec3 pj(u(rng), u(rng), u(rng));
    const double di = rad(rng);
    const double dj = rad(rng);
    const double big_delta = di + dj;
    const double d = (pj - pi).norm();
    HalfSpace hi;
    HalfSpace hj;
    if (cwvd_halfspace(pi, di, pj, dj, 0.5, &hi) == CwvdStatus::kCoincident) continue;
    ASSERT_NE(cwvd_halfspace(pj, dj, pi, di, 0.5, &hj), CwvdStatus::kCoincident);
    for (int k = 0; k < 300; ++k) {
      const Vec3 q = 0.5 * (pi + pj) + Vec3(u(rng), u(rng), u(rng)) * 1.5;
      const bool a_i = hi.contains(q, -1e-12);
      const bool a_j = hj.contains(q, -1e-12);
      ASSERT_FALSE(a_i && a_j) << "overlap, pair " << pair << " d=" << d;
      if (d >= big_delta && a_i) {
        ASSERT_GE((q - pj).norm(), big_delta - 1e-9);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 4000);
}

TEST(Cwvd, CrowdCellsAreDisjoint) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  constexpr int kN = 12;
  for (int trial = 0; trial < 6; ++trial) {
    Vec3 p[kN];
    for (auto& x : p) x = Vec3(u(rng), u(rng), 0.5 * u(rng));
    HalfSpace faces[kN][kN];
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j)
        if (i != j) {
          ASSERT_NE(cwvd_halfspace(p[i], 0.2, p[j], 0.2, 0.5, &faces[i][j]), CwvdStatus::kCoincident);
        }
    for (int k = 0; k < 1500; ++k) {
      const Vec3 q(u(rng), u(rng), 0.5 * u(rng));
      int owners = 0;
      for (int i = 0; i < kN; ++i) {
        bool in = true;
        for (int j = 0; j < kN && in; ++j)
          if (i != j) in = faces[i][j].contains(q, -1e-12);
        if (in) {
          ++owners;
          for (int j = 0; j < kN; ++j)
            if (i != j && (p[i] - p[j]).norm() >= 0.4) {
              ASSERT_GE((q - p[j]).norm(), 0.4 - 1e-9);
            }
        }
      }
      ASSERT_LE(owners, 1) << "point in two cells";
    }
  }
}

}  // namespace
