// proj_W(c_B) against exhaustive search over a fine sampling of W.
#include "irbl/cell/projection.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <random>

#include "irbl/cell/cell_samples.hpp"
#include "irbl/cell/density_centroid.hpp"
#include "test_regions.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::cell;

TEST(Projection, NoWorseThanExhaustiveSearchAndInsideW) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto coarse = std::make_unique<CellSamples>();
  auto fine = std::make_unique<CellSamples>();
  auto sep = std::make_unique<SeparatingHalfSpaces>();
  auto dist = std::make_unique<SampleDistances>();
  const FieldOfView fovs[] = {FieldOfView::lim(), FieldOfView::half(), FieldOfView::full(), FieldOfView{90, 40, 10}};
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    test::RandomCell cell;
    if (!test::make_random_cell(rng, 2.0, 2, 20, false, *sep, cell)) continue;
    const double h = 0.15;
    if (coarse->build(cell.region, h, 0) != SampleStatus::kOk) continue;
    if (fine->build(cell.region, 0.07, 0) != SampleStatus::kOk) continue;
    const Vec3 p = cell.region.center;
    const FovFrame frame(p, Vec3(u(rng), u(rng), 0.3 * u(rng)), fovs[trial % 4]);
    dist->compute(coarse->points(), p + Vec3(u(rng), u(rng), u(rng)) * 6.0);
    const Vec3 c_b = density_centroid(coarse->points(), *dist, 0.7);
    const ProjectionResult r = project_to_visible(coarse->points(), c_b, frame);
    // Exhaustive: nearest visible point over the coarse samples (exact claim) and the fine samples.
    double best_coarse = std::numeric_limits<double>::infinity();
    for (const Vec3& q : coarse->points())
      if (frame.contains(q)) best_coarse = std::min(best_coarse, (q - c_b).norm());
    double best_fine = std::numeric_limits<double>::infinity();
    for (const Vec3& q : fine->points())
      if (frame.contains(q)) best_fine = std::min(best_fine, (q - c_b).norm());
    if (!std::isfinite(best_coarse)) {
      EXPECT_FALSE(r.found);
      continue;
    }
    ASSERT_TRUE(r.found);
    EXPECT_TRUE(frame.contains(r.point));
    EXPECT_TRUE(cell.region.contains(r.point, 1e-9));
    const double got = (r.point - c_b).norm();
    EXPECT_LE(got, best_coarse + 1e-12);             // never worse than the exact sample answer
    EXPECT_LE(got, best_fine + h * std::sqrt(3.0));  // within one coarse cell of the fine optimum
    if (r.centroid_visible) {
      EXPECT_EQ(got, 0.0);
    }
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

}  // namespace
