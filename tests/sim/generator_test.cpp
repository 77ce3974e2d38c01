// Scenario generators (reproducibility, clearance, tau on target) and the Monte Carlo tau of
// eq. (8) against an independent quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "irbl/hal/sim/traversability_mc.hpp"
#include "irbl/hal/sim/world_generators.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::hal::sim;

TEST(Traversability, CorridorMatchesQuadrature) {
  // Two long walls |y| >= w. A robot of radius delta starting at y (|y| <= w - delta) heading at
  // angle theta travels min(cap, (w - delta - y sign(sin)) / |sin theta|) before touching a wall
  // (the walls are far longer than cap). Oracle: midpoint quadrature of that over y and theta.
  const double w = 2.0, delta = 0.3, cap = 20.0;
  World world;
  world.set_ground(true, 0.0);
  world.add(Obstacle::box(Vec3(-300, w, 0), Vec3(300, w + 1, 5)));
  world.add(Obstacle::box(Vec3(-300, -w - 1, 0), Vec3(300, -w, 5)));
  world.build_index(4.0);
  TauConfig cfg;
  cfg.delta = delta;
  cfg.trials = 20000;
  cfg.seed = 9;
  cfg.cap = cap;
  cfg.region_lo = Vec3(-1, -w, 1.0);
  cfg.region_hi = Vec3(1, w, 2.0);
  const TauResult r = estimate_traversability(world, cfg);
  ASSERT_TRUE(r.ok);
  double sum = 0.0;
  const int ny = 400, na = 2000;
  const double ylim = w - delta;
  for (int i = 0; i < ny; ++i) {
    const double y = -ylim + 2.0 * ylim * (i + 0.5) / ny;
    for (int k = 0; k < na; ++k) {
      const double th = 2.0 * std::numbers::pi * (k + 0.5) / na;
      const double s = std::sin(th);
      const double gap = s > 0 ? ylim - y : ylim + y;
      sum += s == 0.0 ? cap : std::min(cap, gap / std::abs(s));
    }
  }
  const double want = sum / (ny * na);
  EXPECT_NEAR(r.tau, want, 4.0 * r.std_error + 1e-3) << "std error " << r.std_error;
  EXPECT_GT(r.rejected_starts, 0u);  // starts within delta of a wall are redrawn
}

TEST(Traversability, FreeTravelMatchesInflatedCylinder) {
  // A sphere of radius delta moving along a line touches a tall cylinder of radius r exactly when
  // its centre reaches the cylinder of radius r + delta.
  World world;
  world.set_ground(false);
  world.add(Obstacle::cylinder(5.0, 0.3, -50.0, 50.0, 0.4));
  world.build_index();
  const double delta = 0.25;
  for (double y0 : {-0.5, 0.0, 0.3, 0.6, 0.9}) {
    const Vec3 p(0.0, y0, 0.0);
    const double perp = std::abs(0.3 - y0);
    const double R = 0.4 + delta;
    const double want = perp < R ? 5.0 - std::sqrt(R * R - perp * perp) : 30.0;
    // Tracing stops within 1e-6 m of clearance; along an oblique ray that is up to a few 1e-6 m.
    EXPECT_NEAR(free_travel_distance(world, p, Vec3::UnitX(), delta, 30.0, false, 1e-6), want, 1e-5) << y0;
    EXPECT_LE(free_travel_distance(world, p, Vec3::UnitX(), delta, 30.0, false, 1e-6), want + 1e-12) << "never past contact";
  }
}

GeneratorParams params(Scenario s, std::uint64_t seed, double tau) {
  GeneratorParams p;
  p.scenario = s;
  p.seed = seed;
  p.robots = s == Scenario::kSingle ? 1 : (s == Scenario::kForest ? 5 : 10);
  p.target_tau = tau;
  p.delta = 0.2;
  return p;
}

TEST(Generators, SameSeedSameWorldOtherSeedOtherWorld) {
  GeneratorParams p = params(Scenario::kSingle, 5, 3.566);
  p.final_trials = 400;  // determinism does not need an accurate tau
  const World a = generate_world(p);
  const World b = generate_world(p);
  p.seed = 6;
  const World c = generate_world(p);
  EXPECT_EQ(a.to_json(), b.to_json());
  EXPECT_NE(a.to_json(), c.to_json());
}

TEST(Generators, TauWithinToleranceOfTarget) {
  // Stated tolerance: 10 % of the target (default 2000 trials), measured again with an
  // independent Monte Carlo seed (2000 trials); or 4 combined standard errors when that is wider.
  for (const auto& [s, tau] : {std::pair{Scenario::kSingle, 2.036}, std::pair{Scenario::kForest, 8.67},
                               std::pair{Scenario::kCrossingObstacles, 6.56}}) {
    const GeneratorParams p = params(s, 3, tau);
    GeneratorInfo info;
    const World w = generate_world(p, &info);
    ASSERT_TRUE(info.ok);
    EXPECT_NEAR(w.tau.value, tau, 0.1 * tau) << to_string(s);
    std::printf("%s: target tau %.3f, recorded %.3f, elements %zu, density %.2f /100 m^2\n", to_string(s), tau, w.tau.value,
                info.elements, info.density);
    TauConfig check = tau_config_for(p, 2000);
    check.seed = 424242;
    const TauResult r = estimate_traversability(w, check);
    const TauResult tuned = estimate_traversability(w, tau_config_for(p, p.final_trials));
    const double tol = std::max(0.1 * tau, 4.0 * std::hypot(r.std_error, tuned.std_error));
    EXPECT_NEAR(r.tau, tau, tol) << to_string(s) << " elements " << info.elements;
    EXPECT_EQ(w.tau.delta, 0.2);
    EXPECT_GT(w.tau.trials, 0u);
  }
}

TEST(Generators, StartsAndGoalsAreClearAndPlaced) {
  for (Scenario s : {Scenario::kSingle, Scenario::kCrossing, Scenario::kCrossingObstacles, Scenario::kForest}) {
    GeneratorParams p = params(s, 8, std::numeric_limits<double>::quiet_NaN());
    p.final_trials = 300;
    const World w = generate_world(p);
    ASSERT_EQ(w.tasks().size(), p.robots) << to_string(s);
    for (const RobotTask& t : w.tasks()) {
      EXPECT_GE(w.distance(t.start), p.start_clearance + p.delta) << to_string(s);
      EXPECT_GE(w.distance(t.goal), p.start_clearance + p.delta) << to_string(s);
      const double len = (t.goal - t.start).norm();
      if (s == Scenario::kCrossing || s == Scenario::kCrossingObstacles) {
        EXPECT_NEAR(t.start.head<2>().norm(), 17.0, 1e-9);
        EXPECT_NEAR(len, 34.0, 1e-9);  // antipodal
      } else {
        EXPECT_NEAR(len, 35.0, 1e-9);
      }
    }
    if (s == Scenario::kCrossing) {
      EXPECT_TRUE(w.obstacles().empty());
      EXPECT_TRUE(std::isnan(w.tau.value));
    } else {
      EXPECT_FALSE(w.obstacles().empty());
    }
  }
}

}  // namespace
