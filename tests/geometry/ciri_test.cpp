// CIRI against brute force: the polytope contains the seed segment, every sampled point of it is
// >= robot_radius from every obstacle point, and reported unseparated points match a recount.
#include "irbl/geometry/ciri_polytope.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "eigen_no_malloc.hpp"
#include "geometry_test_util.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::geom;
using namespace irbl::geom::test;

double seg_dist(const Vec3& a, const Vec3& b, const Vec3& o) {
  const Vec3 u = b - a;
  const double uu = u.squaredNorm();
  const double t = uu > 0 ? std::clamp((o - a).dot(u) / uu, 0.0, 1.0) : 0.0;
  return (a + t * u - o).norm();
}

// Smallest distance from any sample inside the polytope to any obstacle point (brute force), or
// +inf when no sample fell inside. `inside` returns the number of samples used.
double min_clearance(const Polytope& poly, const Vec3& lo, const Vec3& hi, const std::vector<Vec3>& pts,
                     std::mt19937& rng, int samples, int* inside) {
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), uz(lo.z(), hi.z());
  double best = std::numeric_limits<double>::infinity();
  *inside = 0;
  for (int s = 0; s < samples; ++s) {
    const double q[3] = {ux(rng), uy(rng), uz(rng)};
    bool in = true;
    for (const HalfSpace& h : poly.faces()) {
      if (h.n[0] * q[0] + h.n[1] * q[1] + h.n[2] * q[2] > h.d) {
        in = false;
        break;
      }
    }
    if (!in) continue;
    ++*inside;
    for (const Vec3& o : pts) {
      const double dx = q[0] - o[0], dy = q[1] - o[1], dz = q[2] - o[2];
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
  }
  return std::sqrt(best);
}

Polytope cube(const Vec3& c, double h) {
  Polytope p;
  EXPECT_EQ(p.add_box(c - Vec3::Constant(h), c + Vec3::Constant(h)), irbl::ContainerStatus::kOk);
  return p;
}

// Bounding box of the polytope's samples: the bounds cube.
// `inscribed`: the ellipsoid is the polytope's (inflate alone; separate_far cuts without a new MVIE).
void check_safe(const CiriResult& r, const Vec3& sa, const Vec3& sb, const std::vector<Vec3>& pts, double delta,
                const Vec3& c, double h, std::mt19937& rng, const char* what, bool inscribed = true) {
  EXPECT_TRUE(r.polytope.contains(sa, 1e-9)) << what;
  EXPECT_TRUE(r.polytope.contains(sb, 1e-9)) << what;
  EXPECT_LE(r.polytope.size(), irbl::cap::kMaxPolytopeFaces);
  for (int i = 0; inscribed && i < 200; ++i) {
    EXPECT_LE(r.polytope.max_violation(r.ellipsoid.c + r.ellipsoid.L * random_unit(rng)), 1e-7) << what;
  }
  int inside = 0;
  const double clearance =
      min_clearance(r.polytope, c - Vec3::Constant(h), c + Vec3::Constant(h), pts, rng, 6000, &inside);
  EXPECT_GT(inside, 10) << what;
  EXPECT_GE(clearance, delta - 1e-9) << what;
  // Also the vertices of the polytope (the worst points) are safe.
  if (r.polytope.size() > 40) return;  // enumeration cost
  const std::vector<Vec3> verts = brute_vertices(to_vector(r.polytope), 1e-7);
  for (const Vec3& v : verts)
    for (const Vec3& o : pts) EXPECT_GE((v - o).norm(), delta - 1e-6) << what;
}

TEST(Ciri, RandomCloudsAreSafeAndContainSeeds) {
  std::mt19937 rng(41);
  auto ciri = std::make_unique<Ciri>();
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  CiriParams params;
  params.robot_radius = 0.3;
  int ok = 0;
  for (int trial = 0; trial < 12; ++trial) {
    params.start = trial % 2 == 0 ? CiriStart::kNeedle : CiriStart::kLineSeed;
    const Vec3 sa(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
    const Vec3 sb = sa + 1.5 * random_unit(rng);
    std::vector<Vec3> pts;
    while (pts.size() < 150) {
      const Vec3 p(u(rng), u(rng), u(rng));
      if (seg_dist(sa, sb, p) > params.robot_radius + 0.05) pts.push_back(p);
    }
    CiriResult r;
    const CiriStatus s = ciri->inflate(sa, sb, pts, cube(sa, 5.0), params, r);
    ASSERT_TRUE(s == CiriStatus::kOk || s == CiriStatus::kMvieNotConverged) << to_string(s);
    ok += s == CiriStatus::kOk ? 1 : 0;
    EXPECT_FALSE(r.seed_b_clipped);
    EXPECT_EQ(r.points_unseparated, 0u);
    EXPECT_GE(r.iterations, 1u);
    check_safe(r, sa, sb, pts, params.robot_radius, sa, 5.0, rng, "random");
  }
  EXPECT_GE(ok, 10);
}

TEST(Ciri, ForestCloudIsSafe) {
  std::mt19937 rng(43);
  auto ciri = std::make_unique<Ciri>();
  const std::vector<Vec3> pts = forest_cloud(rng, 1024);
  CiriParams params;
  params.robot_radius = 0.25;
  for (int trial = 0; trial < 4; ++trial) {
    params.start = trial < 2 ? CiriStart::kNeedle : CiriStart::kLineSeed;
    const Vec3 sa = Vec3::Zero();
    const Vec3 sb = trial % 2 == 0 ? sa : Vec3(0.5, 0.3, 0.2);
    CiriResult r;
    const CiriStatus s = ciri->inflate(sa, sb, pts, cube(sa, 5.0), params, r);
    ASSERT_TRUE(s == CiriStatus::kOk || s == CiriStatus::kMvieNotConverged) << to_string(s);
    EXPECT_GT(r.ciri_faces, 0u);
    check_safe(r, sa, r.seed_b_used, pts, params.robot_radius, sa, 5.0, rng, "forest");
  }
}

TEST(Ciri, SegmentIntoObstacleIsPulledBack) {
  std::mt19937 rng(44);
  auto ciri = std::make_unique<Ciri>();
  CiriParams params;
  std::vector<Vec3> pts = {Vec3(2.0, 0.05, 0.0), Vec3(-1.5, 1.0, 0.3), Vec3(0.5, -2.0, 1.0)};
  const Vec3 sa = Vec3::Zero();
  const Vec3 sb(3.0, 0.0, 0.0);  // passes 0.05 m from the first point
  CiriResult r;
  const CiriStatus s = ciri->inflate(sa, sb, pts, cube(sa, 4.0), params, r);
  ASSERT_TRUE(s == CiriStatus::kOk || s == CiriStatus::kMvieNotConverged) << to_string(s);
  EXPECT_TRUE(r.seed_b_clipped);
  // On the segment, before the obstacle, and clear of it.
  EXPECT_LT(r.seed_b_used.x(), 2.0 - std::sqrt(0.2 * 0.2 - 0.05 * 0.05) + 1e-9);
  EXPECT_GT(r.seed_b_used.x(), 1.5);
  EXPECT_NEAR(r.seed_b_used.y(), 0.0, 1e-12);
  for (const Vec3& o : pts) EXPECT_GE(seg_dist(sa, r.seed_b_used, o), params.robot_radius);
  check_safe(r, sa, r.seed_b_used, pts, params.robot_radius, sa, 4.0, rng, "clipped");
}

TEST(Ciri, EmptyCloudGivesTheBounds) {
  auto ciri = std::make_unique<Ciri>();
  const Vec3 sa(0.5, -0.2, 0.1);
  const Polytope b = cube(Vec3::Zero(), 2.0);
  CiriResult r;
  ASSERT_EQ(ciri->inflate(sa, sa + Vec3(0.3, 0, 0), std::span<const Vec3>{}, b, CiriParams{}, r), CiriStatus::kOk);
  EXPECT_EQ(r.polytope.size(), 6u);
  EXPECT_EQ(r.ciri_faces, 0u);
  EXPECT_EQ(r.points_used, 0u);
  // The MVIE of the cube is its in-ball (radius 2), up to the solver's 0.5 % log-volume gap.
  EXPECT_NEAR(r.ellipsoid.volume() / (4.0 / 3.0 * 3.14159265358979 * 8.0), 1.0, 0.01);
}

TEST(Ciri, SeedInObstacleHoldsPosition) {
  auto ciri = std::make_unique<Ciri>();
  const Vec3 sa(1.0, 2.0, 3.0);
  std::vector<Vec3> pts = {sa + Vec3(0.1, 0.0, 0.0), Vec3(3, 3, 3)};
  CiriResult r;
  EXPECT_EQ(ciri->inflate(sa, sa + Vec3(1, 0, 0), pts, cube(sa, 5.0), CiriParams{}, r), CiriStatus::kSeedInObstacle);
  EXPECT_EQ(r.status, CiriStatus::kSeedInObstacle);
  EXPECT_TRUE(r.polytope.contains(sa, 1e-12));
  EXPECT_FALSE(r.polytope.contains(sa + Vec3(1e-6, 0, 0), 0.0));  // nothing but the seed
  EXPECT_FALSE(r.polytope.contains(sa - Vec3(0, 1e-6, 0), 0.0));
}

TEST(Ciri, InvalidInputsAreTyped) {
  auto ciri = std::make_unique<Ciri>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 sa = Vec3::Zero();
  std::vector<Vec3> pts = {Vec3(2, 0, 0), Vec3(0, 2, 0)};
  CiriResult r;
  const Polytope b = cube(sa, 5.0);
  std::vector<Vec3> bad = pts;
  bad[1].y() = nan;
  EXPECT_EQ(ciri->inflate(sa, sa, bad, b, CiriParams{}, r), CiriStatus::kInvalidInput);
  EXPECT_TRUE(r.polytope.contains(sa, 1e-12));
  EXPECT_FALSE(r.polytope.contains(sa + Vec3(0, 0, 1e-6)));
  EXPECT_EQ(ciri->inflate(Vec3(nan, 0, 0), sa, pts, b, CiriParams{}, r), CiriStatus::kInvalidInput);
  // Seed a not finite: the output is the empty set.
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(r.polytope.contains(Vec3(i - 25.0, 0.3 * i, 1.0)));
  EXPECT_EQ(ciri->inflate(sa, Vec3(0, nan, 0), pts, b, CiriParams{}, r), CiriStatus::kInvalidInput);
  CiriParams p;
  p.robot_radius = nan;
  EXPECT_EQ(ciri->inflate(sa, sa, pts, b, p, r), CiriStatus::kInvalidInput);
  p = CiriParams{};
  p.max_iterations = 0;
  EXPECT_EQ(ciri->inflate(sa, sa, pts, b, p, r), CiriStatus::kInvalidInput);
  EXPECT_EQ(ciri->inflate(sa, sa, pts, Polytope{}, CiriParams{}, r), CiriStatus::kInvalidInput);
  EXPECT_EQ(ciri->inflate(sa, Vec3(9, 0, 0), pts, b, CiriParams{}, r), CiriStatus::kInvalidInput);  // outside
  std::vector<Vec3> many(irbl::cap::kMaxObstaclePoints + 1, Vec3(3, 3, 3));
  EXPECT_EQ(ciri->inflate(sa, sa, many, b, CiriParams{}, r), CiriStatus::kInvalidInput);
  // And it still works afterwards.
  EXPECT_EQ(ciri->inflate(sa, sa, pts, b, CiriParams{}, r), CiriStatus::kOk);
}

TEST(Ciri, FaceCapacityReportsEveryUnseparatedPoint) {
  // Points on a sphere of radius 1 around the seed: each needs its own face.
  std::mt19937 rng(45);
  auto ciri = std::make_unique<Ciri>();
  CiriParams params;
  params.robot_radius = 0.2;
  for (const std::size_t n : {std::size_t{150}, std::size_t{400}}) {
    std::vector<Vec3> pts;
    for (std::size_t i = 0; i < n; ++i) pts.push_back(random_unit(rng));
    CiriResult r;
    const CiriStatus s = ciri->inflate(Vec3::Zero(), Vec3::Zero(), pts, cube(Vec3::Zero(), 3.0), params, r);
    EXPECT_EQ(s, CiriStatus::kFaceCapacity) << n;
    EXPECT_LE(r.polytope.size(), irbl::cap::kMaxPolytopeFaces);
    std::uint32_t brute = 0;
    for (const Vec3& o : pts) {
      bool sep = false;
      for (const HalfSpace& h : r.polytope.faces()) sep = sep || h.signed_distance(o) >= params.robot_radius * (1 - 1e-12);
      brute += sep ? 0u : 1u;
    }
    EXPECT_EQ(r.points_unseparated, brute) << n;
    EXPECT_GT(r.points_unseparated, 0u) << n;
    EXPECT_TRUE(r.polytope.contains(Vec3::Zero()));
  }
}

// Bounded-point CIRI's second stage: inflate on the nearest points, then the far ones. Oracle:
// every point of the whole cloud (near and far) is >= delta from every sample of the output.
TEST(Ciri, FarPointsGetFacesSoTheWholeCloudIsSeparated) {
  std::mt19937 rng(47);
  auto ciri = std::make_unique<Ciri>();
  CiriParams params;
  params.robot_radius = 0.25;
  std::uint32_t separated = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const std::vector<Vec3> pts = forest_cloud(rng, 1500);
    const Vec3 sa = Vec3::Zero();
    const Vec3 sb = trial % 2 == 0 ? sa : Vec3(0.4, -0.3, 0.1);
    // The nearest 300 to CIRI, the rest beyond (as the pipeline splits the query).
    std::vector<Vec3> sorted = pts;
    std::sort(sorted.begin(), sorted.end(), [](const Vec3& a, const Vec3& b) { return a.norm() < b.norm(); });
    const std::vector<Vec3> near(sorted.begin(), sorted.begin() + 300);
    const std::vector<Vec3> far(sorted.begin() + 300, sorted.end());
    CiriResult r;
    const CiriStatus s = ciri->inflate(sa, sb, near, cube(sa, 5.0), params, r);
    ASSERT_TRUE(s == CiriStatus::kOk || s == CiriStatus::kMvieNotConverged) << to_string(s);
    // Without the second stage the polytope leaves far points in (the test is not vacuous).
    std::uint32_t in_before = 0;
    for (const Vec3& o : far) {
      bool sep = false;
      for (const HalfSpace& h : r.polytope.faces()) sep = sep || h.signed_distance(o) >= params.robot_radius;
      in_before += sep ? 0u : 1u;
    }
    ASSERT_GT(in_before, 0u) << trial;
    const FarSeparation fs = ciri->separate_far(sa, far, params, r);
    EXPECT_EQ(fs.checked, far.size());
    EXPECT_EQ(fs.left, 0u) << trial;
    EXPECT_GT(fs.faces_added, 0u);
    EXPECT_LE(fs.separated, in_before);
    separated += fs.separated;
    check_safe(r, sa, r.seed_b_used, pts, params.robot_radius, sa, 5.0, rng, "near + far", false);
  }
  EXPECT_GT(separated, 0u);
}

TEST(Ciri, FarPointsThatCannotBeSeparatedAreCounted) {
  std::mt19937 rng(48);
  auto ciri = std::make_unique<Ciri>();
  CiriParams params;
  params.robot_radius = 0.2;
  const auto brute_left = [&](const CiriResult& r, const std::vector<Vec3>& far) {
    std::uint32_t n = 0;
    for (const Vec3& o : far) {
      bool sep = false;
      for (const HalfSpace& h : r.polytope.faces()) sep = sep || h.signed_distance(o) >= params.robot_radius * (1 - 1e-12);
      n += sep ? 0u : 1u;
    }
    return n;
  };
  // A far point by the seed segment (no face keeps the segment in) is left; one the bounds exclude is not.
  const Vec3 sa = Vec3::Zero();
  const Vec3 sb(1.0, 0, 0);
  CiriResult r;
  ASSERT_EQ(ciri->inflate(sa, sb, std::vector<Vec3>{Vec3(0, 2.9, 0)}, cube(sa, 3.0), params, r), CiriStatus::kOk);
  const std::vector<Vec3> by_segment{Vec3(0.5, 0.05, 0.0), Vec3(0, 3.5, 0)};
  FarSeparation fs = ciri->separate_far(sa, by_segment, params, r);
  EXPECT_EQ(fs.left, 1u);
  EXPECT_EQ(brute_left(r, by_segment), 1u);
  EXPECT_TRUE(r.polytope.contains(sa, 1e-9));
  EXPECT_TRUE(r.polytope.contains(r.seed_b_used, 1e-9));
  // A polytope already at its face capacity cannot take more faces: every far point still in is counted.
  std::vector<Vec3> shell;
  for (int i = 0; i < 400; ++i) shell.push_back(random_unit(rng));
  ASSERT_EQ(ciri->inflate(sa, sa, shell, cube(sa, 3.0), params, r), CiriStatus::kFaceCapacity);
  std::vector<Vec3> far;
  for (int i = 0; i < 300; ++i) far.push_back(1.1 * random_unit(rng));
  fs = ciri->separate_far(sa, far, params, r);
  const std::uint32_t left = brute_left(r, far);
  EXPECT_EQ(fs.left, left);
  EXPECT_GT(left, 0u);
  EXPECT_LE(r.polytope.size(), irbl::cap::kMaxPolytopeFaces);
  EXPECT_TRUE(r.polytope.contains(sa, 1e-9));
  // A failed inflation is left alone: everything not excluded is counted.
  CiriResult bad;
  ASSERT_EQ(ciri->inflate(sa, sa, std::vector<Vec3>{Vec3(0.1, 0, 0)}, cube(sa, 3.0), params, bad),
            CiriStatus::kSeedInObstacle);
  EXPECT_EQ(ciri->separate_far(sa, std::vector<Vec3>{Vec3(0, 0, 0.05)}, params, bad).left, 1u);
}

TEST(Ciri, NoHeapAndNoEigenMalloc) {
  std::mt19937 rng(46);
  auto ciri = std::make_unique<Ciri>();
  const std::vector<Vec3> pts = forest_cloud(rng, 128);
  const Polytope b = cube(Vec3::Zero(), 5.0);
  auto r = std::make_unique<CiriResult>();
  (void)ciri->inflate(Vec3::Zero(), Vec3::Zero(), pts, b, CiriParams{}, *r);
  irbl::test::AllocGuard guard;
  irbl::test::EigenNoMallocScope no_malloc;
  std::uint32_t faces = 0;
  for (int i = 0; i < 20; ++i) {
    const Vec3 sb(0.02 * i, 0.01 * i, 0.0);
    if (ciri->inflate(Vec3::Zero(), sb, std::span<const Vec3>(pts).first(64), b, CiriParams{}, *r) == CiriStatus::kOk) {
      faces += ciri->separate_far(Vec3::Zero(), std::span<const Vec3>(pts).subspan(64), CiriParams{}, *r).faces_added;
      faces += r->ciri_faces;
    }
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(faces, 0u);
}

}  // namespace
