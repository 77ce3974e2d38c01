// 1,000 CIRI inflations after init (forest cloud, moving seeds, obstacle-point selection in the
// loop as the cell does): zero heap allocations, no Eigen malloc. Host-only (label unit): in
// Debug + ASan under qemu this would take minutes.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"
#include "geometry_test_util.hpp"
#include "irbl/geometry/ciri_polytope.hpp"
#include "irbl/geometry/obstacle_point_selection.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::geom;

TEST(CiriAlloc, ThousandInflationsWithoutHeap) {
  std::mt19937 rng(77);
  const std::vector<Vec3> cloud = test::forest_cloud(rng, 600, 6.0);
  auto selector = std::make_unique<ObstaclePointSelector>();
  auto points = std::make_unique<ObstaclePoints>();
  auto ciri = std::make_unique<Ciri>();
  auto result = std::make_unique<CiriResult>();
  CiriParams params;
  Polytope bounds;
  std::size_t ok = 0;
  PointSelectionResult sel;
  irbl::test::AllocGuard guard;
  irbl::test::EigenNoMallocScope no_malloc;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(0.002 * (i % 100), 0.001 * (i % 50), 0.0);
    const Vec3 sb = p + Vec3(0.3 * ((i % 7) - 3) / 3.0, 0.2, 0.0);
    if (i % 10 == 0) (void)selector->select(cloud, p, 5.2, 0.1, *points, sel);
    bounds.clear();
    (void)bounds.add_box(p - Vec3::Constant(5.0), p + Vec3::Constant(5.0));
    const CiriStatus s = ciri->inflate(p, sb, points->span(), bounds, params, *result);
    ok += (s == CiriStatus::kOk || s == CiriStatus::kMvieNotConverged) ? 1u : 0u;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(ok, 1000u);
}

}  // namespace
