#pragma once
// Scenes for the Cell tests and benchmarks: forest-like obstacle clouds (points on the surfaces of
// vertical cylinders around the robot) and neighbour rings.
#include <cmath>
#include <random>
#include <vector>

#include "irbl/cell/cell.hpp"

namespace irbl::cell::test {

/// `n_points` points on the surfaces of vertical tree trunks (radius 0.15-0.35 m) scattered in a
/// disc of radius `extent` around `centre`, none closer than `clear` to it. Heights -3..3 m.
inline std::vector<Vec3> forest_cloud(const Vec3& centre, std::size_t n_points, double extent, double clear,
                                      std::uint32_t seed, int trees = 40) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  struct Tree {
    double x, y, r;
  };
  std::vector<Tree> forest;
  while (static_cast<int>(forest.size()) < trees) {
    const double a = 2.0 * M_PI * u(rng);
    const double d = extent * std::sqrt(u(rng));
    const double r = 0.15 + 0.2 * u(rng);
    if (d - r < clear) continue;
    forest.push_back({centre.x() + d * std::cos(a), centre.y() + d * std::sin(a), r});
  }
  std::vector<Vec3> pts;
  pts.reserve(n_points);
  for (std::size_t i = 0; i < n_points; ++i) {
    const Tree& t = forest[i % forest.size()];
    const double a = 2.0 * M_PI * u(rng);
    pts.emplace_back(t.x + t.r * std::cos(a), t.y + t.r * std::sin(a), centre.z() - 3.0 + 6.0 * u(rng));
  }
  return pts;
}

/// `n` neighbours on a ring of radius `radius` around `centre` (alternating heights +-0.5 m).
inline std::vector<NeighbourEstimate> neighbour_ring(const Vec3& centre, int n, double radius) {
  std::vector<NeighbourEstimate> out;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n + 0.3;
    out.push_back({centre + Vec3(radius * std::cos(a), radius * std::sin(a), (i % 2 ? 0.5 : -0.5)), 0.2});
  }
  return out;
}

}  // namespace irbl::cell::test
