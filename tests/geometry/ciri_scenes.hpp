#pragma once
// The shared CIRI scenes (tests/geometry/data/ciri_scenes, README there): loader, SUPER's figures
// from reference_super.csv, and the oracles the scene tests and benchmarks judge CIRI with: the
// exact volume of an H-polytope and the brute-force safety check. Test/bench code (heap, I/O).
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "irbl/geometry/halfspace.hpp"
#include "irbl/geometry/polytope.hpp"

#ifndef IRBL_CIRI_SCENES_DIR
#error "IRBL_CIRI_SCENES_DIR must name tests/geometry/data/ciri_scenes"
#endif

namespace irbl::geom::test {

struct CiriScene {
  Vec3 p = Vec3::Zero();  ///< robot position, seed a
  Vec3 b = Vec3::Zero();  ///< seed b
  std::vector<Vec3> points;
};

/// SUPER's output on one scene (reference_super.csv).
struct SuperFigures {
  double volume = 0.0;  ///< m^3
  int faces = 0;
  double us = 0.0;
};

inline constexpr double kSceneRobotRadius = 0.2;
inline constexpr double kSceneBoundsHalf = 5.0;

inline std::string ciri_scenes_dir() { return IRBL_CIRI_SCENES_DIR; }

/// scenes_<n>.bin; empty when the file is missing or malformed.
inline std::vector<CiriScene> load_ciri_scenes(int n) {
  std::ifstream f(ciri_scenes_dir() + "/scenes_" + std::to_string(n) + ".bin", std::ios::binary);
  std::vector<CiriScene> out;
  if (!f) return out;
  char magic[8];
  std::uint32_t count = 0;
  f.read(magic, 8);
  f.read(reinterpret_cast<char*>(&count), 4);
  if (!f || std::memcmp(magic, "CIRISCN1", 8) != 0) return out;
  for (std::uint32_t s = 0; s < count; ++s) {
    std::uint32_t np = 0;
    std::array<double, 6> pb{};
    f.read(reinterpret_cast<char*>(&np), 4);
    f.read(reinterpret_cast<char*>(pb.data()), 48);
    std::vector<float> xyz(3 * static_cast<std::size_t>(np));
    f.read(reinterpret_cast<char*>(xyz.data()), static_cast<std::streamsize>(xyz.size() * sizeof(float)));
    if (!f) return {};
    CiriScene sc;
    sc.p = Vec3(pb[0], pb[1], pb[2]);
    sc.b = Vec3(pb[3], pb[4], pb[5]);
    sc.points.reserve(np);
    for (std::size_t i = 0; i < np; ++i) sc.points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    out.push_back(std::move(sc));
  }
  return out;
}

/// SUPER's figures keyed by (N, iters), indexed by scene.
inline std::map<std::pair<int, int>, std::vector<SuperFigures>> load_super_reference() {
  std::map<std::pair<int, int>, std::vector<SuperFigures>> out;
  std::ifstream f(ciri_scenes_dir() + "/reference_super.csv");
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::array<double, 6> v{};
    for (double& x : v) {
      if (!std::getline(ss, cell, ',')) break;
      x = std::stod(cell);
    }
    auto& rows = out[{static_cast<int>(v[1]), static_cast<int>(v[2])}];
    const auto scene = static_cast<std::size_t>(v[0]);
    if (rows.size() <= scene) rows.resize(scene + 1);
    rows[scene] = SuperFigures{v[3], static_cast<int>(v[4]), v[5]};
  }
  return out;
}

/// The scene's bounds: the box p +- 5 m.
inline Polytope scene_bounds(const CiriScene& s) {
  Polytope b;
  (void)b.add_box(s.p - Vec3::Constant(kSceneBoundsHalf), s.p + Vec3::Constant(kSceneBoundsHalf));
  return b;
}

/// Exact volume of a bounded H-polytope: V = 1/3 sum_i A_i (d_i - n_i . x0) (divergence theorem),
/// each face polygon A_i cut from a large square in its plane by every other half-space
/// (Sutherland-Hodgman). x0 is any point (the seed, for conditioning); faces may be redundant.
template <std::size_t F>
double polytope_volume(const HPolytope<F>& poly, const Vec3& x0, double extent = 100.0) {
  const auto& hs = poly.faces();
  double vol = 0.0;
  std::vector<Vec3> cur;
  std::vector<Vec3> next;
  for (std::size_t i = 0; i < hs.size(); ++i) {
    const Vec3 n = hs[i].n;
    const Vec3 helper = std::abs(n[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = n.cross(helper).normalized();
    const Vec3 e2 = n.cross(e1);
    const Vec3 o = x0 + (hs[i].d - n.dot(x0)) * n;  // x0 projected onto the plane
    cur = {o + extent * (e1 + e2), o + extent * (-e1 + e2), o + extent * (-e1 - e2), o + extent * (e1 - e2)};
    for (std::size_t j = 0; j < hs.size() && !cur.empty(); ++j) {
      if (j == i) continue;
      next.clear();
      for (std::size_t k = 0; k < cur.size(); ++k) {
        const Vec3& a = cur[k];
        const Vec3& b = cur[(k + 1) % cur.size()];
        const double sa = hs[j].signed_distance(a);
        const double sb = hs[j].signed_distance(b);
        if (sa <= 0.0) next.push_back(a);
        if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) next.push_back(a + (sa / (sa - sb)) * (b - a));
      }
      cur.swap(next);
    }
    if (cur.size() < 3) continue;
    Vec3 area2 = Vec3::Zero();  // twice the vector area
    for (std::size_t k = 1; k + 1 < cur.size(); ++k) area2 += (cur[k] - cur[0]).cross(cur[k + 1] - cur[0]);
    vol += 0.5 * std::abs(area2.dot(n)) * (hs[i].d - n.dot(x0)) / 3.0;
  }
  return vol;
}

/// Brute-force safety of one CIRI output on one scene.
struct SceneSafety {
  std::size_t points_inside = 0;  ///< points whose delta-sphere no face excludes
  double worst_intrusion = 0.0;   ///< max over those of (delta - max_f signed distance) [m]
  double seed_violation = 0.0;    ///< max over {s_a, s_b} of the polytope's max violation (> 0: outside)
};

template <std::size_t F>
SceneSafety check_scene_safety(const HPolytope<F>& poly, const std::vector<Vec3>& points, double delta,
                               const Vec3& sa, const Vec3& sb) {
  SceneSafety s;
  for (const Vec3& o : points) {
    double best = -1e300;  // the face that keeps o farthest outside
    for (const HalfSpace& h : poly.faces()) best = std::max(best, h.signed_distance(o));
    if (best < delta) {
      ++s.points_inside;
      s.worst_intrusion = std::max(s.worst_intrusion, delta - best);
    }
  }
  s.seed_violation = std::max(poly.max_violation(sa), poly.max_violation(sb));
  return s;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace irbl::geom::test
