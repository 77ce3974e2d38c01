// RapidCheck properties of CIRI: for any seeded random cloud, radius and seed segment, the
// polytope contains the (possibly pulled-back) segment and every sampled point of it is at least
// robot_radius from every obstacle point (brute force), unless the seed is in an obstacle.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "geometry_test_util.hpp"
#include "irbl/geometry/ciri_polytope.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::geom;

RC_GTEST_PROP(CiriProperty, PolytopeIsCollisionFreeAndHoldsSeeds, ()) {
  const auto seed = *rc::gen::inRange<std::uint32_t>(1, 1000000);
  const auto n_points = *rc::gen::inRange<std::size_t>(0, 250);
  const double delta = *rc::gen::inRange(5, 60) / 100.0;
  const bool forest = *rc::gen::arbitrary<bool>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Vec3> pts;
  if (forest) {
    pts = test::forest_cloud(rng, n_points, 5.2, 0.2);
  } else {
    for (std::size_t i = 0; i < n_points; ++i) pts.push_back(Vec3(u(rng), u(rng), u(rng)));
  }
  const Vec3 sa(0.2 * u(rng), 0.2 * u(rng), 0.1 * u(rng));
  const Vec3 sb = sa + 0.4 * Vec3(u(rng), u(rng), 0.3 * u(rng));
  Polytope bounds;
  RC_ASSERT(bounds.add_box(sa - Vec3::Constant(5.0), sa + Vec3::Constant(5.0)) == irbl::ContainerStatus::kOk);
  RC_PRE(bounds.contains(sb));
  auto ciri = std::make_unique<Ciri>();
  CiriResult r;
  CiriParams params;
  params.robot_radius = delta;
  const CiriStatus s = ciri->inflate(sa, sb, pts, bounds, params, r);
  double dmin_a = 1e9;
  for (const Vec3& o : pts) dmin_a = std::min(dmin_a, (o - sa).norm());
  if (dmin_a < delta) {
    RC_ASSERT(s == CiriStatus::kSeedInObstacle);
    return;
  }
  RC_ASSERT(s != CiriStatus::kInvalidInput);
  RC_ASSERT(s != CiriStatus::kSeedInObstacle);
  RC_ASSERT(r.polytope.contains(sa, 1e-9));
  RC_ASSERT(r.polytope.contains(r.seed_b_used, 1e-9));
  if (s == CiriStatus::kFaceCapacity) return;  // then only points_unseparated == 0 would be safe
  std::uniform_real_distribution<double> us(-5.0, 5.0);
  for (int k = 0; k < 1500; ++k) {
    const Vec3 q = sa + Vec3(us(rng), us(rng), us(rng));
    if (!r.polytope.contains(q)) continue;
    for (const Vec3& o : pts) RC_ASSERT((q - o).norm() >= delta - 1e-9);
  }
}

}  // namespace
