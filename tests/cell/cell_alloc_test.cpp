// Zero heap allocations (AllocGuard) and no Eigen mallocs (EigenNoMallocScope) across 10,000 cell
// steps after init, with neighbours, obstacle points (CIRI), the beta_min search and the p_bar rule
// exercised. Coarse sampling (h = 0.6 m; 1.0 m in Debug/ASan builds) keeps 10,000 steps fast; the
// code paths are the same as at the default spacing (only the sample count differs).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "alloc_guard.hpp"
#include "cell_fixtures.hpp"
#include "eigen_no_malloc.hpp"
#include "irbl/cell/cell.hpp"
#include "irbl/cell/rbl2d.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::cell;

#ifndef IRBL_CELL_ALLOC_STEPS
#define IRBL_CELL_ALLOC_STEPS 10000
#endif
#ifndef IRBL_CELL_ALLOC_CIRI_STEPS
#define IRBL_CELL_ALLOC_CIRI_STEPS 10000
#endif
#ifndef IRBL_CELL_ALLOC_SPACING
#define IRBL_CELL_ALLOC_SPACING 0.6
#endif
constexpr int kSteps = IRBL_CELL_ALLOC_STEPS;
constexpr int kCiriSteps = IRBL_CELL_ALLOC_CIRI_STEPS;

template <typename CellT>
void run_steps(CellT& cell, const CellParams& params, const std::vector<Vec3>& cloud,
               const std::vector<NeighbourEstimate>& nbs, int steps, int& failures, int& beta_min_steps) {
  CellInput in;
  in.heading = Vec3::UnitX();
  in.neighbours = nbs;
  in.obstacle_points = cloud;
  in.velocity = Vec3(0.5, 0, 0);
  CellOutput out;
  Vec3 p(0, 0, 1);
  for (int k = 0; k < steps; ++k) {
    in.position = p;
    in.waypoint = Vec3((k / 500) % 2 == 0 ? 8.0 : -8.0, 1.0, 1.0);  // the goal flips: turns, holds
    const CellStatus s = cell.step(in, params, out);
    if (is_failure(s)) {
      ++failures;
    } else {
      beta_min_steps += out.diag.beta_min_active ? 1 : 0;
      const Vec3 step = out.desired_position - p;
      const double len = step.norm();
      p += len > 0.02 ? Vec3(step * (0.02 / len)) : step;  // bounded-speed single integrator
      if ((out.desired_heading - in.heading).norm() > 1e-9) in.heading = out.desired_heading;
    }
  }
}

TEST(CellAllocation, NoHeapAndNoEigenMallocOver10000Steps) {
  auto cell = std::make_unique<Cell>();
  auto rbl = std::make_unique<Rbl2dCell>();
  CellParams params;
  params.sample_spacing = IRBL_CELL_ALLOC_SPACING;
  params.min_samples = 0;
  const std::vector<Vec3> cloud = irbl::cell::test::forest_cloud(Vec3(0, 0, 1), 150, 6.0, 1.0, 77, 12);
  std::vector<NeighbourEstimate> nbs = irbl::cell::test::neighbour_ring(Vec3(0, 0, 1), 3, 3.0);
  nbs.push_back({Vec3(1.3, 0.4, 1.0), 0.2});  // a face 0.65 m ahead: c_B nears it, beta_min acts
  int failures = 0;
  int beta_min_steps = 0;
  run_steps(*cell, params, cloud, nbs, 2, failures, beta_min_steps);  // warm-up after init
  {
    irbl::test::AllocGuard guard;
    irbl::test::EigenNoMallocScope no_eigen_malloc;
    run_steps(*cell, params, cloud, nbs, kCiriSteps, failures, beta_min_steps);
    CellParams planes = params;
    planes.obstacle_set = ObstacleSetMethod::kSeparatingHalfSpaces;
    run_steps(*cell, planes, cloud, nbs, kSteps, failures, beta_min_steps);
    run_steps(*rbl, params, cloud, nbs, kSteps / 10, failures, beta_min_steps);
    EXPECT_EQ(guard.allocations(), 0u);
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(beta_min_steps, 0);  // the search path ran inside the guard
}

// The overflow paths at their capacities: a full obstacle set (4,096 points, a shell that runs CIRI
// out of faces), more neighbours than kMaxNeighbours and finite coverages, under the same guard.
TEST(CellAllocation, NoHeapOnTheOverflowPaths) {
  auto cell = std::make_unique<Cell>();
  CellParams params;
  params.sample_spacing = IRBL_CELL_ALLOC_SPACING;
  params.min_samples = 0;
  std::vector<Vec3> cloud = irbl::cell::test::forest_cloud(Vec3(0, 0, 1), irbl::cap::kMaxObstaclePoints / 2, 6.0, 2.5, 78, 30);
  for (std::size_t i = 0; cloud.size() < irbl::cap::kMaxObstaclePoints; ++i) {  // Fibonacci shell, 1.5 m
    const double n = static_cast<double>(irbl::cap::kMaxObstaclePoints / 2);
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / n;
    const double a = 2.399963229728653 * static_cast<double>(i);
    cloud.push_back(Vec3(0, 0, 1) + 1.5 * Vec3(std::sqrt(1 - z * z) * std::cos(a), std::sqrt(1 - z * z) * std::sin(a), z));
  }
  const std::vector<NeighbourEstimate> nbs =
      irbl::cell::test::neighbour_ring(Vec3(0, 0, 1), static_cast<int>(irbl::cap::kMaxNeighbours) + 16, 4.5);
  CellInput in;
  in.heading = Vec3::UnitX();
  in.position = Vec3(0, 0, 1);
  in.waypoint = Vec3(8, 1, 1);
  in.neighbours = nbs;
  in.obstacle_points = cloud;
  in.obstacle_coverage = 4.0;
  in.neighbour_coverage = 6.0;
  CellOutput out;
  (void)cell->step(in, params, out);  // warm-up after init
  int face_capacity = 0, dropped = 0;
  {
    irbl::test::AllocGuard guard;
    irbl::test::EigenNoMallocScope no_eigen_malloc;
    for (int k = 0; k < 20; ++k) {
      in.position = Vec3(0.01 * k, 0, 1);
      (void)cell->step(in, params, out);
      face_capacity += out.diag.ciri_face_capacity ? 1 : 0;
      dropped += out.diag.neighbours_dropped > 0 ? 1 : 0;
    }
    EXPECT_EQ(guard.allocations(), 0u);
  }
  EXPECT_EQ(face_capacity, 20);  // both overflow paths ran inside the guard
  EXPECT_EQ(dropped, 20);
}

}  // namespace
