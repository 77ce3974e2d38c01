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
  // Up to the capacity (drawn from the case's generator: RapidCheck's ranges scale with its size
  // parameter and would keep most clouds small); a shell of points around the seed runs CIRI out
  // of faces (kFaceCapacity), which is checked below too.
  std::mt19937 rng(seed);
  const std::size_t n_points = std::uniform_int_distribution<std::size_t>(0, irbl::cap::kMaxObstaclePoints)(rng);
  const double delta = *rc::gen::inRange(5, 60) / 100.0;
  const int kind = *rc::gen::inRange(0, 3);  // 0 uniform, 1 forest, 2 shell
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Vec3> pts;
  if (kind == 1) {
    pts = test::forest_cloud(rng, n_points, 5.2, 0.2);
  } else if (kind == 2) {
    const double radius = 1.0 + 0.2 * std::abs(u(rng));
    for (std::size_t i = 0; i < n_points; ++i) {
      const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n_points);
      const double a = 2.399963229728653 * static_cast<double>(i);
      const double rho = std::sqrt(1.0 - z * z);
      pts.push_back(radius * Vec3(rho * std::cos(a), rho * std::sin(a), z));
    }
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
  params.start = *rc::gen::element(CiriStart::kNeedle, CiriStart::kLineSeed);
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
  // Out of faces, the polytope is safe against every point but the points_unseparated it reports
  // (the cell shrinks S to the nearest of those): count them by brute force.
  std::vector<Vec3> unexcluded;
  for (const Vec3& o : pts) {
    bool excluded = false;
    for (const HalfSpace& h : r.polytope.faces()) excluded = excluded || h.signed_distance(o) >= delta * (1.0 - 1e-9);
    if (!excluded) unexcluded.push_back(o);
  }
  if (s == CiriStatus::kFaceCapacity) {
    RC_TAG("face capacity");
    RC_ASSERT(unexcluded.size() <= r.points_unseparated);
  }
  std::vector<Vec3> checked;  // every point, less those reported unseparated when out of faces
  for (const Vec3& o : pts) {
    if (s != CiriStatus::kFaceCapacity || std::find(unexcluded.begin(), unexcluded.end(), o) == unexcluded.end()) {
      checked.push_back(o);
    }
  }
  std::uniform_real_distribution<double> us(-5.0, 5.0);
  const std::size_t samples = std::max<std::size_t>(200, 375000 / std::max<std::size_t>(pts.size(), 250));
  for (std::size_t k = 0; k < samples; ++k) {
    const Vec3 q = sa + Vec3(us(rng), us(rng), us(rng));
    if (!r.polytope.contains(q)) continue;
    for (const Vec3& o : checked) RC_ASSERT((q - o).norm() >= delta - 1e-9);
  }
}

}  // namespace
