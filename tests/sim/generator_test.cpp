// Scenario generators (reproducibility, clearance, tau on target) and the Monte Carlo tau of
// eq. (8) against an independent quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <tuple>

#include "irbl/models/sim_rng.hpp"
#include "irbl/models/traversability_mc.hpp"
#include "irbl/models/world_generators.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::models;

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

namespace boolean_model {
// Tall cylinders of radius r with centres uniform in the square |x|, |y| <= half: inside the square
// (away from its edge by more than r + delta) the field is a Boolean model of intensity n, whose
// free path from a random free point in a random horizontal direction is exactly exponential with
// mean 1 / (2 n (r + delta)) (the linear contact distribution of a Boolean model).
World cylinders(std::size_t m, double half, double r, std::uint64_t seed) {
  World w;
  w.set_ground(true, 0.0);
  SimRng rng(seed);
  for (std::size_t k = 0; k < m; ++k) {
    const double x = rng.uniform(-half, half), y = rng.uniform(-half, half);
    w.add(Obstacle::cylinder(x, y, 0.0, 5.0, r));
  }
  w.build_index(2.0);
  return w;
}
TauConfig planar(double half_region, double delta, bool censor) {
  TauConfig c;
  c.delta = delta;
  c.trials = 6000;
  c.seed = 31;
  c.cap = 20.0;
  c.region_lo = Vec3(-half_region, -half_region, 1.5);
  c.region_hi = Vec3(half_region, half_region, 2.5);
  c.censor_at_region_edge = censor;
  return c;
}
}  // namespace boolean_model

TEST(Traversability, CensoredTauIsTheBooleanModelMeanFreePath) {
  using namespace boolean_model;
  // The oracle is an ensemble value, so the estimate is pooled over independent fields (one field's
  // local density varies by 10-20 % over a region this size); the standard error is taken from the
  // spread over fields.
  const double r = 0.3, delta = 0.2, n = 0.2;
  const double lambda = 1.0 / (2.0 * n * (r + delta));  // 5 m
  constexpr int kFields = 24;
  struct Pool {
    double sum = 0.0, contacts = 0.0, mean = 0.0, m2 = 0.0;
    int k = 0;
    void add(const TauResult& t) {
      sum += t.tau * static_cast<double>(t.contacts);  // sum of d over the field's trials
      contacts += static_cast<double>(t.contacts);
      ++k;
      const double d = t.tau - mean;
      mean += d / k;
      m2 += d * (t.tau - mean);
    }
    double tau() const { return sum / contacts; }
    double se() const { return std::sqrt(m2 / (k - 1) / k); }
  };
  Pool wide_big, wide_small, finite_c;
  double finite_sample_mean = 0.0;
  for (int f = 0; f < kFields; ++f) {
    // Field wider than the region: intensity n everywhere the trials go.
    const World wide = cylinders(static_cast<std::size_t>(n * 50.0 * 50.0), 25.0, r, 100 + f);
    TauConfig big = planar(12.0, delta, true), small = planar(4.0, delta, true);
    big.trials = small.trials = 1500;
    big.seed = small.seed = 7 + f;
    const TauResult tb = estimate_traversability(wide, big), ts = estimate_traversability(wide, small);
    ASSERT_TRUE(tb.ok && ts.ok && tb.contacts > 0 && ts.contacts > 0);
    wide_big.add(tb);
    wide_small.add(ts);
    // A finite field: obstacles only inside the 16 m region.
    const World finite = cylinders(static_cast<std::size_t>(n * 16.0 * 16.0), 8.0, r, 500 + f);
    TauConfig fc = planar(8.0, delta, true), fs = planar(8.0, delta, false);
    fc.trials = fs.trials = 1500;
    const TauResult tc = estimate_traversability(finite, fc), tsm = estimate_traversability(finite, fs);
    ASSERT_TRUE(tc.ok && tsm.ok && tc.contacts > 0);
    finite_c.add(tc);
    finite_sample_mean += tsm.tau / kFields;
  }
  std::printf("lambda %.3f: wide field, 24 m region %.3f +- %.3f, 8 m region %.3f +- %.3f; finite 16 m field: censored %.3f "
              "+- %.3f, sample mean %.3f\n",
              lambda, wide_big.tau(), wide_big.se(), wide_small.tau(), wide_small.se(), finite_c.tau(), finite_c.se(),
              finite_sample_mean);
  EXPECT_NEAR(wide_big.tau(), lambda, 4.0 * wide_big.se());
  // A small region censors most trials and still reads the same mean free path.
  EXPECT_NEAR(wide_small.tau(), lambda, 4.0 * wide_small.se());
  // Finite field: the discs missing just outside its edge thin it by a few per cent; the sample
  // mean counts every ray that leaves the field at the 20 m cap and reads it as far more open.
  EXPECT_NEAR(finite_c.tau(), lambda, 4.0 * finite_c.se() + 0.1 * lambda);
  EXPECT_GT(finite_sample_mean, 1.4 * lambda);
  // No obstacle: no contact, an unbounded mean free path.
  World empty;
  empty.set_ground(true, 0.0);
  empty.build_index(2.0);
  const TauResult e = estimate_traversability(empty, planar(8.0, delta, true));
  EXPECT_TRUE(e.ok);
  EXPECT_EQ(e.contacts, 0u);
  EXPECT_TRUE(std::isinf(e.tau));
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

TEST(Generators, LowTauTargetsForLargeRobotsAreReached) {
  // The paper's rows for delta = 0.5 and 1 m (Tables 3 and 4). With the sample-mean tau the
  // crossing-obstacles disc could not go below about 6.4 m whatever its density (rays leaving it
  // counted 20 m), so the bisection filled the disc; the censored tau reaches each target.
  for (const auto& [s, delta, tau] : {std::tuple{Scenario::kCrossingObstacles, 0.5, 4.60},
                                      std::tuple{Scenario::kCrossingObstacles, 1.0, 2.21},
                                      std::tuple{Scenario::kForest, 1.0, 4.17}}) {
    GeneratorParams p = params(s, 1, tau);
    p.delta = delta;
    GeneratorInfo info;
    const World w = generate_world(p, &info);
    ASSERT_TRUE(info.ok);
    EXPECT_NEAR(w.tau.value, tau, 0.1 * tau) << to_string(s) << " delta " << delta;
    EXPECT_EQ(w.tau.method, "hal-sim-montecarlo-planar-censored");
    std::printf("%s delta %.1f: target tau %.2f, recorded %.3f, %zu elements (%.1f /100 m^2)\n", to_string(s), delta, tau,
                w.tau.value, info.elements, info.density);
  }
}

TEST(Generators, ForestSpansThePathLength) {
  // The forest ends 2.5 m short of the column of starts and of goals: 15 m at the paper's 35 m
  // (Table IV's worlds), 37.5 m for the 80 m field mission of Table V.
  for (const double length : {35.0, 80.0}) {
    GeneratorParams p = params(Scenario::kForest, 3, std::numeric_limits<double>::quiet_NaN());
    p.robots = 3;
    p.path_length = length;
    p.final_trials = 300;
    const TauConfig tc = tau_config_for(p, 300);
    EXPECT_DOUBLE_EQ(tc.region_lo.x(), -(0.5 * length - 2.5));
    EXPECT_DOUBLE_EQ(tc.region_hi.x(), 0.5 * length - 2.5);
    EXPECT_DOUBLE_EQ(tc.region_hi.y(), 15.0);
    const World w = generate_world(p);
    ASSERT_EQ(w.tasks().size(), 3u);
    for (const RobotTask& t : w.tasks()) {
      EXPECT_DOUBLE_EQ(t.start.x(), -0.5 * length);
      EXPECT_DOUBLE_EQ(t.goal.x(), 0.5 * length);
    }
    double reach = 0.0;  // farthest obstacle anchor (axis, centre or min corner) along x
    for (const auto& o : w.obstacles()) reach = std::max(reach, std::abs(o.p0.x()));
    EXPECT_GT(reach, 0.5 * length - 5.0) << "the forest fills the mission, not only its middle";
    EXPECT_LT(reach, 0.5 * length) << "no obstacle beyond the starts and goals";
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
