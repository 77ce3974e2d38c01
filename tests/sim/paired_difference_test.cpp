// The paired bootstrap against analytic cases: a constant shift has a zero-width interval at the
// shift; non-finite pairs are skipped; for many normal differences the interval approaches the
// normal-theory mean +- 1.96 sigma / sqrt(n); and pairing cancels a shared per-seed spread that an
// unpaired comparison of the two means could not see through.
#include "paired_difference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using irbl::sim::paired_difference;

TEST(PairedDifference, ConstantShiftHasAZeroWidthInterval) {
  const std::vector<double> base{10, 50, 3, 80, 20};
  std::vector<double> var;
  for (const double b : base) var.push_back(b - 2.5);
  const auto d = paired_difference(base, var);
  EXPECT_EQ(d.n, 5u);
  EXPECT_DOUBLE_EQ(d.mean, -2.5);
  EXPECT_DOUBLE_EQ(d.lo, -2.5);
  EXPECT_DOUBLE_EQ(d.hi, -2.5);
}

TEST(PairedDifference, NonFinitePairsAreSkipped) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> base{1, nan, 3, 4};
  const std::vector<double> var{2, 5, nan, 6};
  const auto d = paired_difference(base, var);
  EXPECT_EQ(d.n, 2u);
  EXPECT_DOUBLE_EQ(d.mean, 1.5);  // (2 - 1 + 6 - 4) / 2
  EXPECT_LE(d.lo, d.mean);
  EXPECT_GE(d.hi, d.mean);
  EXPECT_TRUE(std::isnan(paired_difference(std::vector<double>{nan}, std::vector<double>{1}).mean));
}

TEST(PairedDifference, IntervalMatchesNormalTheoryForManyPairs) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> base, var;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    base.push_back(0.0);
    var.push_back(0.3 + noise(rng));
  }
  const auto d = paired_difference(base, var);
  double m = 0, s2 = 0;
  for (const double v : var) m += v / n;
  for (const double v : var) s2 += (v - m) * (v - m) / (n - 1);
  const double half = 1.96 * std::sqrt(s2 / n);
  EXPECT_NEAR(d.mean, m, 1e-12);
  EXPECT_NEAR(d.lo, m - half, 0.15 * half);
  EXPECT_NEAR(d.hi, m + half, 0.15 * half);
}

TEST(PairedDifference, PairingCancelsTheSeedSpread) {
  // Seeds differ by tens of seconds; the change saves 1 s +- 0.2 on every seed.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> seed_time(20.0, 120.0);
  std::normal_distribution<double> jitter(0.0, 0.2);
  std::vector<double> base, var;
  for (int k = 0; k < 10; ++k) {
    base.push_back(seed_time(rng));
    var.push_back(base.back() - 1.0 + jitter(rng));
  }
  const auto d = paired_difference(base, var);
  EXPECT_LT(d.hi, 0.0);  // the saving is resolved from 10 seeds
  EXPECT_GT(d.lo, -1.5);
  // Deterministic: the same call gives the same interval.
  const auto again = paired_difference(base, var);
  EXPECT_EQ(d.lo, again.lo);
  EXPECT_EQ(d.hi, again.hi);
}

}  // namespace
