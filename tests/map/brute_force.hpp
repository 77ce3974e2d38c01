#pragma once
// Independent oracles for the map tests: exact segment-voxel intersection by slab clipping, and
// small helpers. Deliberately share no code with core/ beyond the key type.
#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "irbl/map/voxel_key.hpp"

namespace irbl::map::test {

using KeyTuple = std::tuple<int, int, int>;

inline KeyTuple tup(const VoxelKey& k) { return {k.x, k.y, k.z}; }

inline KeyTuple floor_key(const Vec3& p, double res) {
  return {static_cast<int>(std::floor(p.x() / res)), static_cast<int>(std::floor(p.y() / res)),
          static_cast<int>(std::floor(p.z() / res))};
}

/// Length of segment a-b inside the box [lo, hi] (slab clipping).
inline double clipped_length(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  double t0 = 0.0;
  double t1 = 1.0;
  const Vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (a[i] < lo[i] || a[i] >= hi[i]) return 0.0;
      continue;
    }
    double ta = (lo[i] - a[i]) / d[i];
    double tb = (hi[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0 ? (t1 - t0) * d.norm() : 0.0;
}

/// Voxels the segment passes through with more than `eps` of length, plus the end voxels.
inline std::set<KeyTuple> segment_voxels(const Vec3& a, const Vec3& b, double res, double eps = 1e-9) {
  std::set<KeyTuple> out;
  const KeyTuple ka = floor_key(a, res);
  const KeyTuple kb = floor_key(b, res);
  out.insert(ka);
  out.insert(kb);
  const int x0 = std::min(std::get<0>(ka), std::get<0>(kb)), x1 = std::max(std::get<0>(ka), std::get<0>(kb));
  const int y0 = std::min(std::get<1>(ka), std::get<1>(kb)), y1 = std::max(std::get<1>(ka), std::get<1>(kb));
  const int z0 = std::min(std::get<2>(ka), std::get<2>(kb)), z1 = std::max(std::get<2>(ka), std::get<2>(kb));
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Vec3 lo(x * res, y * res, z * res);
        if (clipped_length(a, b, lo, lo + Vec3::Constant(res)) > eps) out.insert({x, y, z});
      }
  return out;
}

}  // namespace irbl::map::test
