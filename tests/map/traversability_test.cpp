// Traversability tau (eq. 8): empty box vs a deterministic quadrature of the same integral, a
// lattice of cylinders vs an independent brute-force marching simulation, and the voxel-map world
// vs the analytic world of the same voxel-aligned boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "irbl/map/global_map.hpp"
#include "irbl/map/traversability.hpp"
#include "irbl/map/voxel_travel_world.hpp"

namespace {

using irbl::Vec3;
using irbl::map::DirectionSampling;
using irbl::map::TraversabilityConfig;
using irbl::map::TraversabilityStatus;
using irbl::map::TravelWorld;

struct EmptyWorld final : TravelWorld {
  bool sphere_free(const Vec3&, double) const override { return true; }
  double free_travel(const Vec3&, const Vec3&, double, double max_travel) const override { return max_travel; }
};

/// Exit distance of the ray from p along u out of the box [lo, hi] (independent of the core).
double exit_dist(const Vec3& lo, const Vec3& hi, const Vec3& p, const Vec3& u) {
  double t = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (u[a] > 1e-15) t = std::min(t, (hi[a] - p[a]) / u[a]);
    if (u[a] < -1e-15) t = std::min(t, (lo[a] - p[a]) / u[a]);
  }
  return t;
}

TEST(Traversability, EmptyBoxMatchesQuadrature) {
  TraversabilityConfig c;
  c.region_min = Vec3(0, 0, 0);
  c.region_max = Vec3(4, 3, 2);
  c.delta = 0.25;
  c.trials = 10000;
  c.seed = 42;
  const auto r = irbl::map::traversability(EmptyWorld{}, c);
  ASSERT_EQ(r.status, TraversabilityStatus::kOk);
  EXPECT_EQ(r.trials, 10000u);
  EXPECT_EQ(r.capped, 0u);
  // Quadrature of E = (1/V) int_K (1/4pi) int_S2 dist(x, u) du dx over the box shrunk by delta:
  // midpoint rule in x, Fibonacci sphere in u.
  const Vec3 lo = c.region_min + Vec3::Constant(c.delta);
  const Vec3 hi = c.region_max - Vec3::Constant(c.delta);
  const int nx = 16, ndir = 300;
  std::vector<Vec3> dirs;
  for (int i = 0; i < ndir; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / ndir;
    const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    dirs.emplace_back(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
  }
  double sum = 0.0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j)
      for (int k = 0; k < nx; ++k) {
        const Vec3 p = lo + (hi - lo).cwiseProduct(Vec3(i + 0.5, j + 0.5, k + 0.5) / nx);
        for (const Vec3& u : dirs) sum += exit_dist(lo, hi, p, u);
      }
  const double expected = sum / (static_cast<double>(nx) * nx * nx * ndir);
  EXPECT_NEAR(r.tau, expected, 4.0 * r.std_error + 0.005 * expected) << "quadrature " << expected;
  // Same seed, same tau; another seed differs.
  c.trials = 500;
  const double t500 = irbl::map::traversability(EmptyWorld{}, c).tau;
  EXPECT_EQ(irbl::map::traversability(EmptyWorld{}, c).tau, t500);
  c.seed = 43;
  EXPECT_NE(irbl::map::traversability(EmptyWorld{}, c).tau, t500);
}

/// Vertical cylinders of radius rc on a square lattice (spacing a, first axis at a/2), analytic.
struct CylinderLattice final : TravelWorld {
  double a = 1.0, rc = 0.15;
  int n = 4;  // n x n cylinders in [0, n a]^2
  bool sphere_free(const Vec3& p, double delta) const override {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double dx = p.x() - (i + 0.5) * a, dy = p.y() - (j + 0.5) * a;
        if (dx * dx + dy * dy < (rc + delta) * (rc + delta)) return false;
      }
    return true;
  }
  double free_travel(const Vec3& p, const Vec3& u, double delta, double max_travel) const override {
    double best = max_travel;
    const double R = rc + delta;
    const double qa = u.x() * u.x() + u.y() * u.y();
    if (qa < 1e-15) return best;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double fx = p.x() - (i + 0.5) * a, fy = p.y() - (j + 0.5) * a;
        const double qb = 2.0 * (fx * u.x() + fy * u.y());
        const double qc = fx * fx + fy * fy - R * R;
        const double disc = qb * qb - 4 * qa * qc;
        if (disc < 0) continue;
        const double t = (-qb - std::sqrt(disc)) / (2 * qa);
        if (t >= 0 && t < best) best = t;
      }
    return best;
  }
};

TEST(Traversability, CylinderLatticeMatchesBruteForceSimulation) {
  CylinderLattice w;
  TraversabilityConfig c;
  c.region_min = Vec3(0, 0, 0);
  c.region_max = Vec3(4, 4, 2);
  c.delta = 0.2;
  c.trials = 2500;
  c.seed = 7;
  const auto r = irbl::map::traversability(w, c);
  ASSERT_EQ(r.status, TraversabilityStatus::kOk);
  EXPECT_GT(r.rejected_starts, 0u);
  // Brute force: own RNG, own rejection, marching in 1 cm steps against every cylinder and wall.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> ux(0.0, 4.0), uz(0.0, 2.0), u01(0.0, 1.0);
  const double R = w.rc + c.delta;
  const auto collides = [&](const Vec3& p) {
    if (p.x() < c.delta || p.y() < c.delta || p.z() < c.delta || p.x() > 4 - c.delta || p.y() > 4 - c.delta ||
        p.z() > 2 - c.delta)
      return true;
    for (int i = 0; i < w.n; ++i)
      for (int j = 0; j < w.n; ++j) {
        const double dx = p.x() - (i + 0.5), dy = p.y() - (j + 0.5);
        if (dx * dx + dy * dy < R * R) return true;
      }
    return false;
  };
  const int n = 2500;
  const double h = 0.01;
  double sum = 0.0, sum2 = 0.0;
  for (int l = 0; l < n; ++l) {
    Vec3 p;
    do p = Vec3(ux(rng), ux(rng), uz(rng));
    while (collides(p));
    const double z = 2 * u01(rng) - 1, phi = 2 * std::numbers::pi * u01(rng);
    const Vec3 u(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    double s = 0.0;
    while (!collides(p + (s + h) * u)) s += h;
    s += 0.5 * h;  // the contact lies within the last step
    sum += s;
    sum2 += s * s;
  }
  const double mean = sum / n;
  const double se = std::sqrt((sum2 / n - mean * mean) / n);
  EXPECT_NEAR(r.tau, mean, 4.0 * std::hypot(se, r.std_error) + h) << "brute force " << mean;
}

TEST(Traversability, BadInputAndNoFreeStart) {
  TraversabilityConfig c;
  c.trials = 0;
  EXPECT_EQ(irbl::map::traversability(EmptyWorld{}, c).status, TraversabilityStatus::kBadInput);
  c = TraversabilityConfig{};
  c.region_max = Vec3(1, std::nan(""), 1);
  EXPECT_EQ(irbl::map::traversability(EmptyWorld{}, c).status, TraversabilityStatus::kBadInput);
  struct Full final : TravelWorld {
    bool sphere_free(const Vec3&, double) const override { return false; }
    double free_travel(const Vec3&, const Vec3&, double, double) const override { return 0.0; }
  };
  c = TraversabilityConfig{};
  c.delta = 0.1;
  c.max_start_attempts = 50;
  const auto r = irbl::map::traversability(Full{}, c);
  EXPECT_EQ(r.status, TraversabilityStatus::kNoFreeStart);
  EXPECT_EQ(r.rejected_starts, 50u);
}

// Analytic world of axis-aligned boxes; free_travel by fine marching + bisection (test-side).
struct Boxes final : TravelWorld {
  std::vector<std::pair<Vec3, Vec3>> boxes;
  double gap2(const Vec3& p, const std::pair<Vec3, Vec3>& b) const {
    return (b.first - p).cwiseMax(p - b.second).cwiseMax(0.0).squaredNorm();
  }
  bool sphere_free(const Vec3& p, double delta) const override {
    for (const auto& b : boxes)
      if (gap2(p, b) < delta * delta) return false;
    return true;
  }
  double free_travel(const Vec3& p, const Vec3& u, double delta, double max_travel) const override {
    // Sphere tracing: the distance to the nearest box minus delta is a safe step.
    double s = 0.0;
    while (s < max_travel) {
      double d = 1e300;
      for (const auto& b : boxes) d = std::min(d, std::sqrt(gap2(p + s * u, b)));
      if (d - delta < 1e-7) return s;
      s += d - delta;
    }
    return max_travel;
  }
};

TEST(Traversability, VoxelWorldMatchesTheAnalyticWorldOfTheSameBoxes) {
  using Map = irbl::map::GlobalMap<20, 20, 10, 16>;
  irbl::map::GlobalMapConfig gc;
  gc.origin = Vec3(0, 0, 0);
  gc.resolution = 0.2;
  gc.inflation_radius = 0.0;
  auto map = std::make_unique<Map>(gc);
  Boxes analytic;
  // Boxes in voxel units [x0, x1) x [y0, y1) x [z0, z1).
  const int spec[][6] = {{3, 5, 4, 7, 0, 10}, {10, 12, 10, 13, 0, 6}, {14, 18, 3, 5, 2, 4}, {6, 8, 14, 16, 0, 10}};
  for (const auto& b : spec) {
    analytic.boxes.emplace_back(Vec3(b[0], b[2], b[4]) * 0.2, Vec3(b[1], b[3], b[5]) * 0.2);
    for (int x = b[0]; x < b[1]; ++x)
      for (int y = b[2]; y < b[3]; ++y)
        for (int z = b[4]; z < b[5]; ++z)
          ASSERT_EQ(map->set_state(irbl::map::VoxelKey{x, y, z}, irbl::map::VoxelState::kOccupied),
                    irbl::map::MapStatus::kOk);
  }
  const irbl::map::VoxelTravelWorld<Map> voxels(*map);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  int agree = 0, total = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p(u(rng), u(rng), 0.5 * u(rng));
    ASSERT_EQ(voxels.sphere_free(p, 0.2), analytic.sphere_free(p, 0.2));
    if (!analytic.sphere_free(p, 0.2)) continue;
    Vec3 d(u(rng) - 2, u(rng) - 2, 0.5 * (u(rng) - 2));
    d.normalize();
    ++total;
    if (std::fabs(voxels.free_travel(p, d, 0.2, 6.0) - analytic.free_travel(p, d, 0.2, 6.0)) < 2e-3) ++agree;
  }
  EXPECT_GT(total, 100);
  EXPECT_GE(agree, total - total / 50);  // grazing contacts shorter than a march step may differ
  TraversabilityConfig c;
  c.region_min = Vec3(0, 0, 0);
  c.region_max = Vec3(4, 4, 2);
  c.delta = 0.2;
  c.trials = 400;
  const auto tv = irbl::map::traversability(voxels, c);
  const auto ta = irbl::map::traversability(analytic, c);
  ASSERT_EQ(tv.status, TraversabilityStatus::kOk);
  EXPECT_EQ(tv.rejected_starts, ta.rejected_starts);  // same starts: sphere_free agrees
  EXPECT_NEAR(tv.tau, ta.tau, 0.02 * ta.tau);
}

}  // namespace
