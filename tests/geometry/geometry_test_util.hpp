#pragma once
// Shared oracles for geometry tests: random polytopes and brute-force vertex enumeration.
#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "irbl/geometry/halfspace.hpp"
#include "irbl/geometry/polytope.hpp"

namespace irbl::geom::test {

inline Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  while (v.norm() < 1e-6) v = Vec3(g(rng), g(rng), g(rng));
  return v.normalized();
}

inline HalfSpace make_face(const Vec3& n, double d) {
  HalfSpace h;
  h.n = n.normalized();
  h.d = d / n.norm();
  return h;
}

/// Box [-half, half] around `center` plus `extra` random faces at distance in [dmin, dmax] of it.
inline std::vector<HalfSpace> random_polytope(std::mt19937& rng, const Vec3& center, double half, int extra,
                                              double dmin, double dmax) {
  std::vector<HalfSpace> hs;
  for (int a = 0; a < 3; ++a) {
    hs.push_back(make_face(Vec3::Unit(a), center[a] + half));
    hs.push_back(make_face(-Vec3::Unit(a), -(center[a] - half)));
  }
  std::uniform_real_distribution<double> u(dmin, dmax);
  for (int i = 0; i < extra; ++i) {
    const Vec3 n = random_unit(rng);
    hs.push_back(make_face(n, n.dot(center) + u(rng)));
  }
  return hs;
}

/// Every vertex (intersection of 3 planes satisfying all half-spaces within tol).
inline std::vector<Vec3> brute_vertices(const std::vector<HalfSpace>& hs, double tol = 1e-9) {
  std::vector<Vec3> out;
  const std::size_t n = hs.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Matrix3d a;
        a.row(0) = hs[i].n.transpose();
        a.row(1) = hs[j].n.transpose();
        a.row(2) = hs[k].n.transpose();
        if (std::abs(a.determinant()) < 1e-10) continue;
        const Vec3 x = a.fullPivLu().solve(Vec3(hs[i].d, hs[j].d, hs[k].d));
        bool ok = true;
        for (const HalfSpace& h : hs) {
          if (h.signed_distance(x) > tol) {
            ok = false;
            break;
          }
        }
        if (ok) out.push_back(x);
      }
  return out;
}

template <std::size_t F>
inline std::vector<HalfSpace> to_vector(const HPolytope<F>& p) {
  return std::vector<HalfSpace>(p.faces().begin(), p.faces().end());
}

inline bool contains_all(const std::vector<HalfSpace>& hs, const Vec3& q, double tol = 0.0) {
  for (const HalfSpace& h : hs)
    if (h.signed_distance(q) > tol) return false;
  return true;
}

}  // namespace irbl::geom::test

namespace irbl::geom::test {

/// Forest-like cloud: vertical trunks (cylinders of radius 0.15-0.35 m) on a jittered grid around
/// the origin, points sampled on trunk surfaces for z in [-2, 2], kept within `range` of the
/// origin; trunks closer than `clear` to the origin are skipped (the robot stands in a gap).
inline std::vector<Vec3> forest_cloud(std::mt19937& rng, std::size_t n_points, double range = 5.2,
                                      double clear = 0.8) {
  struct Trunk {
    double x, y, r;
  };
  std::vector<Trunk> trunks;
  std::uniform_real_distribution<double> jitter(-0.6, 0.6);
  std::uniform_real_distribution<double> radius(0.15, 0.35);
  for (double gx = -6.0; gx <= 6.0; gx += 2.0)
    for (double gy = -6.0; gy <= 6.0; gy += 2.0) {
      Trunk t{gx + 1.0 + jitter(rng), gy + 1.0 + jitter(rng), radius(rng)};
      if (std::hypot(t.x, t.y) - t.r < clear) continue;
      if (std::hypot(t.x, t.y) - t.r > range) continue;
      trunks.push_back(t);
    }
  std::vector<Vec3> pts;
  if (trunks.empty()) return pts;
  std::uniform_real_distribution<double> ang(0.0, 2.0 * 3.14159265358979323846);
  std::uniform_real_distribution<double> z(-2.0, 2.0);
  std::size_t guard = 0;
  while (pts.size() < n_points && guard++ < 100 * n_points) {
    const Trunk& t = trunks[rng() % trunks.size()];
    const double a = ang(rng);
    const Vec3 p(t.x + t.r * std::cos(a), t.y + t.r * std::sin(a), z(rng));
    if (p.norm() <= range) pts.push_back(p);
  }
  return pts;
}

}  // namespace irbl::geom::test
