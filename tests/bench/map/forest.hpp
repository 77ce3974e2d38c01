#pragma once
// Synthetic forest for the map benchmarks: vertical cylinder trunks on flat ground, and a LiDAR
// scan of it cast analytically (MID-360-like: 360 deg azimuth, -7..52 deg elevation).
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "irbl/geometry/types.hpp"

namespace irbl::bench {

struct Tree {
  double x, y, r;
};

/// Trees on a jittered grid of `spacing` over [x0, x1] x [y0, y1], radius 0.1..0.3 m.
inline std::vector<Tree> make_forest(double x0, double x1, double y0, double y1, double spacing, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.35 * spacing, 0.35 * spacing), radius(0.1, 0.3);
  std::vector<Tree> trees;
  for (double x = x0 + 0.5 * spacing; x < x1; x += spacing)
    for (double y = y0 + 0.5 * spacing; y < y1; y += spacing) trees.push_back({x + jitter(rng), y + jitter(rng), radius(rng)});
  return trees;
}

/// First hit of the ray o + t d (t > 0) with trunks or the ground z = ground_z; < 0 if none.
inline double cast(const std::vector<Tree>& trees, double ground_z, const Vec3& o, const Vec3& d) {
  double best = -1.0;
  if (d.z() < 0.0) best = (ground_z - o.z()) / d.z();
  const double qa = d.x() * d.x() + d.y() * d.y();
  if (qa < 1e-12) return best;
  for (const Tree& t : trees) {
    const double fx = o.x() - t.x, fy = o.y() - t.y;
    const double qb = 2.0 * (fx * d.x() + fy * d.y());
    const double qc = fx * fx + fy * fy - t.r * t.r;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0) continue;
    const double s = (-qb - std::sqrt(disc)) / (2.0 * qa);
    if (s > 0.0 && (best < 0.0 || s < best)) best = s;
  }
  return best;
}

/// `n` returns from sensor `o`: rays on an azimuth x elevation grid (jittered); rays with no hit
/// within 40 m give no return and are replaced by further rays.
inline std::vector<Vec3> forest_scan(const std::vector<Tree>& trees, double ground_z, const Vec3& o, std::size_t n,
                                     unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> az(0.0, 2.0 * std::numbers::pi), el(-7.0, 52.0);
  std::vector<Vec3> pts;
  while (pts.size() < n) {
    const double a = az(rng), e = el(rng) * std::numbers::pi / 180.0;
    const Vec3 d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    const double t = cast(trees, ground_z, o, d);
    if (t > 0.0 && t < 40.0) pts.push_back(o + t * d);
  }
  return pts;
}

}  // namespace irbl::bench
