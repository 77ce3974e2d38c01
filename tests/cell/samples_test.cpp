// Discretisation of B (sec. III step ii) against brute force over the raw inputs.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "irbl/cell/cell_samples.hpp"
#include "test_regions.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::cell;

// Every sample: inside S, every CWVD half-space (recomputed from the neighbour positions), and >= delta
// from every obstacle point. And the sample set is exactly the grid points of B (brute-force grid scan).
TEST(CellSamples, SamplesAreSafeAndCompleteVsBruteForce) {
  std::mt19937 rng(21);
  auto samples = std::make_unique<CellSamples>();
  auto sep = std::make_unique<SeparatingHalfSpaces>();
  int built = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const bool planar = trial % 4 == 3;  // planar cells: trials 3 (and 7)
    test::RandomCell cell;
    if (!test::make_random_cell(rng, 1.2, 4, 30, planar, *sep, cell)) continue;
    const double h = 0.1;
    const SampleStatus st = samples->build(cell.region, h, 0);
    if (st == SampleStatus::kEmpty) continue;
    ASSERT_EQ(st, SampleStatus::kOk);
    ++built;
    const Vec3 p = cell.region.center;
    for (const Vec3& q : samples->points()) {
      ASSERT_LT((q - p).norm(), cell.region.radius);
      for (const Vec3& nb : cell.neighbours) {
        irbl::geom::HalfSpace hs;
        ASSERT_EQ(cwvd_halfspace(p, cell.delta, nb, 0.2, 0.5, &hs), CwvdStatus::kOk);
        ASSERT_LE(hs.signed_distance(q), 0.0);
      }
      for (const Vec3& o : cell.obstacles) ASSERT_GE((q - o).norm(), cell.delta);
      if (planar) {
        ASSERT_EQ(q.z(), p.z());
      }
    }
    // Completeness: brute-force enumeration of the grid p + h (i, j, k).
    const double hs = samples->spacing();
    ASSERT_DOUBLE_EQ(hs, h);
    const int n = static_cast<int>(cell.region.radius / hs);
    std::size_t expected = 0;
    for (int k = planar ? 0 : -n; k <= (planar ? 0 : n); ++k)
      for (int j = -n; j <= n; ++j)
        for (int i = -n; i <= n; ++i) {
          const Vec3 q = p + hs * Vec3(i, j, k);
          if (cell.region.contains(q, -1e-7)) ++expected;  // clearly inside
        }
    EXPECT_GE(samples->size(), expected);
    EXPECT_LE(samples->size(), expected + expected / 100 + 5);  // only boundary ties may differ
  }
  EXPECT_GE(built, 4);
}

TEST(CellSamples, CoarsensToCapacityAndReportsSpacing) {
  CellRegion region;
  region.center = Vec3(1, 2, 3);
  region.radius = 5.0;
  auto samples = std::make_unique<CellSamples>();
  ASSERT_EQ(samples->build(region, 0.05, 0), SampleStatus::kOk);  // 4.2M points requested
  EXPECT_LE(samples->size(), CellSamples::kCapacity);
  EXPECT_GT(samples->size(), CellSamples::kCapacity / 2);
  EXPECT_GT(samples->spacing(), 0.05);
  // Ball volume / h^3 ~ count: the reported spacing is the one used.
  const double expected = 4.0 / 3.0 * M_PI * 125.0 / std::pow(samples->spacing(), 3);
  EXPECT_NEAR(static_cast<double>(samples->size()), expected, 0.05 * expected);
}

TEST(CellSamples, RefinesTinyCellsAndRejectsBadInput) {
  CellRegion region;
  region.center = Vec3::Zero();
  region.radius = 0.3;
  auto samples = std::make_unique<CellSamples>();
  ASSERT_EQ(samples->build(region, 0.2, 500), SampleStatus::kOk);
  EXPECT_LT(samples->spacing(), 0.2);
  EXPECT_GT(samples->size(), 100u);
  region.radius = NAN;
  EXPECT_EQ(samples->build(region, 0.2, 0), SampleStatus::kInvalidInput);
  region.radius = 1.0;
  irbl::geom::HalfSpace h;
  h.n = Vec3::UnitX();
  h.d = -2.0;  // excludes the whole ball
  ASSERT_EQ(region.faces.push_back(h), irbl::ContainerStatus::kOk);
  EXPECT_EQ(samples->build(region, 0.2, 0), SampleStatus::kEmpty);
}

}  // namespace
