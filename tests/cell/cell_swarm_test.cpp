// Property (seeded loops): robots stepping their cells against each other in a toy kinematic loop
// (single integrators moving toward p^D = proj_W(c_B) or holding, bounded speed, heading snapped to
// h^D) never come closer than 2 delta (= Delta_ij for equal radii). No obstacles: the property is
// about set A (eqs. 1-3); C is the separating-plane fallback (no points -> no faces).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "irbl/cell/cell.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::cell;

struct SwarmRun {
  double min_distance = std::numeric_limits<double>::infinity();
  int failures = 0;
  double progress = 0.0;  // mean distance travelled toward the goals
};

SwarmRun simulate(std::vector<Vec3> p, const std::vector<Vec3>& goals, const CellParams& params, int steps,
                  double v_max) {
  const std::size_t n = p.size();
  std::vector<std::unique_ptr<Cell>> cells;
  std::vector<Vec3> heading(n);
  for (std::size_t i = 0; i < n; ++i) {
    cells.push_back(std::make_unique<Cell>());
    heading[i] = Vec3(goals[i] - p[i]).normalized();
  }
  const std::vector<Vec3> start = p;
  SwarmRun run;
  std::vector<NeighbourEstimate> nbs;
  std::vector<Vec3> next(n);
  CellOutput out;
  const double max_step = v_max * params.dt();
  for (int k = 0; k < steps; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      nbs.clear();
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) nbs.push_back({p[j], params.delta});
      CellInput in;
      in.position = p[i];
      in.heading = heading[i];
      in.neighbours = nbs;
      in.waypoint = goals[i];
      const CellStatus s = cells[i]->step(in, params, out);
      next[i] = p[i];
      if (is_failure(s)) {
        ++run.failures;
        continue;
      }
      const Vec3 d = out.desired_position - p[i];
      const double len = d.norm();
      next[i] = p[i] + (len > max_step ? Vec3(d * (max_step / len)) : d);
      heading[i] = out.desired_heading;
    }
    p = next;  // synchronous update: every robot moved on the same snapshot
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) run.min_distance = std::min(run.min_distance, (p[i] - p[j]).norm());
  }
  for (std::size_t i = 0; i < n; ++i)
    run.progress += ((goals[i] - start[i]).norm() - (goals[i] - p[i]).norm()) / static_cast<double>(n);
  return run;
}

CellParams swarm_params(const FieldOfView& fov) {
  CellParams params;
  params.sample_spacing = 0.45;
  params.min_samples = 0;
  params.obstacle_set = ObstacleSetMethod::kSeparatingHalfSpaces;
  params.fov = fov;
  return params;
}

TEST(CellSwarm, TwoRobotsHeadOnKeepTwoDelta) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int seed = 0; seed < 4; ++seed) {
    const double off = u(rng);
    const std::vector<Vec3> p = {Vec3(-3, off, 1), Vec3(3, -off, 1 + 0.2 * u(rng))};
    const std::vector<Vec3> goals = {Vec3(4, off, 1), Vec3(-4, -off, 1)};
    const CellParams params = swarm_params(seed % 2 ? FieldOfView::full() : FieldOfView::planar_2d());
    const SwarmRun r = simulate(p, goals, params, 220, 1.0);
    EXPECT_EQ(r.failures, 0);
    EXPECT_GE(r.min_distance, 2.0 * params.delta) << "seed " << seed;
    EXPECT_GT(r.progress, 1.0) << "seed " << seed;  // they do move (not a vacuous pass)
    std::printf("head-on seed %d: min distance %.3f m, progress %.2f m\n", seed, r.min_distance, r.progress);
  }
}

TEST(CellSwarm, CircleCrossingKeepsTwoDelta) {
  // Seeds 4-5: a denser crowd (8 robots on a 2.5 m circle) at 2 m/s (0.1 m per cell step).
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    const bool dense = seed >= 4;
    const int n = dense ? 8 : 6;
    const double ring = dense ? 2.5 : 3.5;
    std::vector<Vec3> p;
    std::vector<Vec3> goals;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n + u(rng);
      p.emplace_back(ring * std::cos(a), ring * std::sin(a), 1.0 + u(rng));
      goals.emplace_back(-4.0 * std::cos(a), -4.0 * std::sin(a), 1.0);
    }
    const CellParams params = swarm_params(seed == 2 ? FieldOfView::half() : FieldOfView::full());
    const SwarmRun r = simulate(p, goals, params, dense ? 150 : 200, dense ? 2.0 : 1.0);
    EXPECT_EQ(r.failures, 0);
    EXPECT_GE(r.min_distance, 2.0 * params.delta) << "seed " << seed;
    EXPECT_GT(r.progress, 1.0) << "seed " << seed;
    std::printf("crossing seed %u: min distance %.3f m, progress %.2f m\n", seed, r.min_distance, r.progress);
  }
}

}  // namespace
