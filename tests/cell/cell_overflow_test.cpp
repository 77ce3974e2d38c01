// The cell's safe-overflow rules (config/capacities.hpp): when a capacity overflows, upstream or in
// the cell, B must stay clear of everything left out. Oracle: brute force over the whole input
// (every obstacle point, every neighbour's CWVD face, every direction an unseen robot may be in),
// never over what the cell kept; each test also checks that the overflow really happened.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "cell_fixtures.hpp"
#include "irbl/cell/cell.hpp"
#include "irbl/cell/cwvd.hpp"
#include "irbl/config/capacities.hpp"

namespace {

using irbl::Vec3;
using irbl::cell::Cell;
using irbl::cell::CellInput;
using irbl::cell::CellOutput;
using irbl::cell::CellParams;
using irbl::cell::CellStatus;
using irbl::cell::NeighbourEstimate;

CellParams params() {
  CellParams p;
  p.sample_spacing = 0.25;
  return p;
}

double min_distance(const Vec3& q, const std::vector<Vec3>& pts) {
  double d = std::numeric_limits<double>::infinity();
  for (const Vec3& o : pts) d = std::min(d, (q - o).norm());
  return d;
}

// The least distance from any sample of B to any of `pts`: the brute-force clearance.
double worst_clearance(const Cell& cell, const std::vector<Vec3>& pts) {
  double worst = std::numeric_limits<double>::infinity();
  for (const Vec3& q : cell.samples()) worst = std::min(worst, min_distance(q, pts));
  return worst;
}

// Points evenly on a sphere (Fibonacci lattice).
std::vector<Vec3> sphere_points(const Vec3& c, double r, int n) {
  std::vector<Vec3> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double rho = std::sqrt(1.0 - z * z);
    out.push_back(c + r * Vec3(rho * std::cos(golden * i), rho * std::sin(golden * i), z));
  }
  return out;
}

TEST(CellOverflow, ObstacleCoverageShrinksSSoNoPointLeftOutIsWithinDelta) {
  const CellParams prm = params();
  const Vec3 p(0, 0, 2);
  // A forest up to 9 m; the map query kept only the points nearer than 2.5 m (coverage).
  const std::vector<Vec3> all = irbl::cell::test::forest_cloud(p, 3000, 9.0, 0.8, 5, 60);
  const double coverage = 2.5;
  std::vector<Vec3> kept;
  for (const Vec3& o : all) {
    if ((o - p).norm() < coverage) kept.push_back(o);
  }
  ASSERT_LT(kept.size(), all.size());
  // Without the coverage the cell would reach a point left out (the check is not vacuous).
  auto cell = std::make_unique<Cell>();
  CellInput in;
  in.position = p;
  in.waypoint = p + Vec3(5, 0, 0);
  in.obstacle_points = kept;
  CellOutput out;
  ASSERT_FALSE(irbl::cell::is_failure(cell->step(in, prm, out)));
  EXPECT_LT(worst_clearance(*cell, all), prm.delta);

  cell->reset();
  in.obstacle_coverage = coverage;
  const CellStatus st = cell->step(in, prm, out);
  ASSERT_FALSE(irbl::cell::is_failure(st));
  EXPECT_EQ(st, CellStatus::kCellShrunk);
  EXPECT_TRUE(out.diag.shrunk_for_obstacles);
  EXPECT_NEAR(out.diag.sensing_radius, coverage - prm.delta - prm.obstacle_margin, 1e-12);
  ASSERT_GT(cell->samples().size(), 10u);
  EXPECT_GE(worst_clearance(*cell, all), prm.delta - 1e-9);
  for (const Vec3& q : cell->samples()) EXPECT_LE((q - p).norm(), out.diag.sensing_radius + 1e-9);
  EXPECT_GE(min_distance(out.desired_position, all), prm.delta - 1e-9);
}

// The pipeline gives CIRI the nearest points and the rest as far points: B must be clear of both.
TEST(CellOverflow, FarObstaclePointsAreKeptOutOfB) {
  const CellParams prm = params();
  const Vec3 p(0, 0, 2);
  std::vector<Vec3> all = irbl::cell::test::forest_cloud(p, 3000, 9.0, 0.8, 5, 60);
  std::sort(all.begin(), all.end(), [&p](const Vec3& a, const Vec3& b) { return (a - p).norm() < (b - p).norm(); });
  // Near: the points within 2.5 m (as a truncated query would keep them); far: the rest.
  std::size_t n_near = 0;
  while (n_near < all.size() && (all[n_near] - p).norm() < 2.5) ++n_near;
  const std::span<const Vec3> near = std::span<const Vec3>(all).first(n_near);
  const std::span<const Vec3> far = std::span<const Vec3>(all).subspan(n_near);
  for (const auto method : {irbl::cell::ObstacleSetMethod::kCiri, irbl::cell::ObstacleSetMethod::kSeparatingHalfSpaces}) {
    CellParams m = prm;
    m.obstacle_set = method;
    auto cell = std::make_unique<Cell>();
    CellInput in;
    in.position = p;
    in.waypoint = p + Vec3(5, 0, 0);
    in.obstacle_points = near;
    CellOutput out;
    // The near points alone leave far ones inside B (not vacuous).
    ASSERT_FALSE(irbl::cell::is_failure(cell->step(in, m, out)));
    EXPECT_LT(worst_clearance(*cell, all), m.delta);

    cell->reset();
    in.obstacle_points_far = far;
    const CellStatus st = cell->step(in, m, out);
    ASSERT_FALSE(irbl::cell::is_failure(st)) << irbl::cell::to_string(st);
    EXPECT_EQ(out.diag.far_points, far.size());
    ASSERT_GT(cell->samples().size(), 10u);
    EXPECT_GE(worst_clearance(*cell, all), m.delta - 1e-9);
    EXPECT_GE(min_distance(out.desired_position, all), m.delta - 1e-9);
    if (method == irbl::cell::ObstacleSetMethod::kCiri) {
      // CIRI separates them with extra faces: S keeps its radius.
      EXPECT_GT(out.diag.far_separated, 0u);
      EXPECT_EQ(out.diag.far_left, 0u);
      EXPECT_FALSE(out.diag.shrunk_for_obstacles);
      EXPECT_DOUBLE_EQ(out.diag.sensing_radius, m.r_s);
    } else {
      // The separator does not take them: S stops short of the nearest one left in.
      EXPECT_TRUE(out.diag.shrunk_for_obstacles);
      EXPECT_LT(out.diag.sensing_radius, m.r_s);
    }
  }
}

TEST(CellOverflow, MoreNeighboursThanFitKeepsBInsideEveryFace) {
  const CellParams prm = params();
  const Vec3 p(0, 0, 2);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int dropped_runs = 0;
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<NeighbourEstimate> nbs;
    // Far more robots than kMaxNeighbours, most of them within reach of S (faces that cut it).
    while (nbs.size() < irbl::cap::kMaxNeighbours + 40) {
      const Vec3 d(U(rng), U(rng), 0.3 * U(rng));
      if (d.norm() < 0.1) continue;
      const double r = 1.2 + 7.0 * std::abs(U(rng));
      nbs.push_back({p + r * d.normalized(), 0.2});
    }
    auto cell = std::make_unique<Cell>();
    CellInput in;
    in.position = p;
    in.waypoint = p + Vec3(5, 0, 0);
    in.neighbours = nbs;
    CellOutput out;
    const CellStatus st = cell->step(in, prm, out);
    ASSERT_FALSE(irbl::cell::is_failure(st)) << irbl::cell::to_string(st);
    EXPECT_LE(out.diag.cwvd_faces, irbl::cap::kMaxNeighbours);
    if (out.diag.neighbours_dropped > 0) {
      ++dropped_runs;
      EXPECT_EQ(st, CellStatus::kNeighboursTruncated);
      EXPECT_LT(out.diag.sensing_radius, prm.r_s);
    }
    ASSERT_FALSE(cell->samples().empty());
    for (const Vec3& q : cell->samples()) {
      for (const NeighbourEstimate& nb : nbs) {
        irbl::geom::HalfSpace h;
        ASSERT_NE(irbl::cell::cwvd_halfspace(p, prm.delta, nb.position, nb.radius, prm.cwvd_epsilon, &h),
                  irbl::cell::CwvdStatus::kInvalidInput);
        EXPECT_LE(h.signed_distance(q), 1e-9) << "sample outside the face of a neighbour at " << nb.position.transpose();
      }
    }
  }
  EXPECT_EQ(dropped_runs, 6);  // every trial overflowed
}

TEST(CellOverflow, UnseenNeighbourRangeKeepsBInsideItsFaceInEveryDirection) {
  const CellParams prm = params();
  const Vec3 p(0, 0, 2);
  auto cell = std::make_unique<Cell>();
  CellInput in;
  in.position = p;
  in.waypoint = p + Vec3(5, 0, 0);
  in.neighbour_coverage = 3.0;  // a robot the tracker could not hold is at least 3 m away
  CellOutput out;
  const CellStatus st = cell->step(in, prm, out);
  ASSERT_EQ(st, CellStatus::kCellShrunk);
  EXPECT_TRUE(out.diag.shrunk_for_neighbours);
  // Oracle: the CWVD face (eqs. 1-3) of a robot 3 m away in each of 2,000 directions admits every
  // sample (for d >= 2 Delta the face lies Delta + eps (d - 2 Delta) from p: 1.5 m here).
  const std::vector<Vec3> dirs = sphere_points(Vec3::Zero(), 1.0, 2000);
  ASSERT_FALSE(cell->samples().empty());
  const double Delta = 2.0 * prm.delta;
  const double offset = Delta + prm.cwvd_epsilon * (3.0 - 2.0 * Delta);
  double farthest = 0.0;
  for (const Vec3& q : cell->samples()) {
    farthest = std::max(farthest, (q - p).norm());
    for (const Vec3& u : dirs) EXPECT_LE(u.dot(q - p), offset + 1e-9);
  }
  EXPECT_GT(farthest, offset - 2.0 * prm.sample_spacing);  // S was cut to the face, not below it
}

TEST(CellOverflow, CiriOutOfFacesShrinksSToTheNearestUnexcludedPoint) {
  // A shell of 4,000 points 2 m around p: every point needs a face of its own (a face tangent to
  // one sphere excludes no other point of the shell), far more than kMaxCiriCandidateFaces.
  const CellParams prm = params();
  const Vec3 p(0, 0, 2);
  const std::vector<Vec3> shell = sphere_points(p, 2.0, 4000);
  auto cell = std::make_unique<Cell>();
  CellInput in;
  in.position = p;
  in.waypoint = p + Vec3(5, 0, 0);
  in.obstacle_points = shell;
  CellOutput out;
  const CellStatus st = cell->step(in, prm, out);
  ASSERT_FALSE(irbl::cell::is_failure(st)) << irbl::cell::to_string(st);
  EXPECT_TRUE(out.diag.ciri_face_capacity);
  EXPECT_EQ(st, CellStatus::kCellShrunk);
  EXPECT_LE(out.diag.sensing_radius, 2.0 - prm.delta + 1e-9);
  ASSERT_GT(cell->samples().size(), 10u);
  EXPECT_GE(worst_clearance(*cell, shell), prm.delta - 1e-9);
}

TEST(CellOverflow, CiriOutOfFacesWithNoRoomLeftHolds) {
  // The same shell 0.3 m around p: what is left after the shrink (0.1 m) is less than a sample
  // step, so the cell holds.
  const CellParams prm = params();
  const Vec3 p(0, 0, 2);
  const std::vector<Vec3> shell = sphere_points(p, prm.delta + 0.1, 4000);
  auto cell = std::make_unique<Cell>();
  CellInput in;
  in.position = p;
  in.waypoint = p + Vec3(5, 0, 0);
  in.obstacle_points = shell;
  CellOutput out;
  EXPECT_EQ(cell->step(in, prm, out), CellStatus::kObstacleFaceCapacity);
  EXPECT_TRUE(out.diag.ciri_face_capacity);
  EXPECT_TRUE(out.diag.holding);
  EXPECT_EQ(out.desired_position, p);
}

TEST(CellOverflow, SamplesOverCapacityCoarsenTheGridInsideB) {
  CellParams prm = params();
  prm.sample_spacing = 0.05;  // the whole ball at 5 cm: ~4.2 million points, far over the capacity
  const Vec3 p(0, 0, 2);
  auto cell = std::make_unique<Cell>();
  CellInput in;
  in.position = p;
  in.waypoint = p + Vec3(5, 0, 0);
  CellOutput out;
  ASSERT_FALSE(irbl::cell::is_failure(cell->step(in, prm, out)));
  EXPECT_TRUE(out.diag.samples_coarsened);
  EXPECT_GT(out.diag.effective_spacing, prm.sample_spacing);
  EXPECT_LE(cell->samples().size(), irbl::cap::kMaxCellSamples);
  for (const Vec3& q : cell->samples()) EXPECT_LE((q - p).norm(), prm.r_s + 1e-9);
}

TEST(CellOverflow, NanCoverageIsInvalidInputAndHolds) {
  const CellParams prm = params();
  auto cell = std::make_unique<Cell>();
  CellInput in;
  in.position = Vec3(0, 0, 2);
  in.obstacle_coverage = std::numeric_limits<double>::quiet_NaN();
  CellOutput out;
  EXPECT_EQ(cell->step(in, prm, out), CellStatus::kInvalidInput);
  EXPECT_TRUE(out.diag.holding);
}

}  // namespace
