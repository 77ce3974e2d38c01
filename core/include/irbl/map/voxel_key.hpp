#pragma once
// Integer voxel coordinates on a world-anchored lattice: voxel k covers [k*res, (k+1)*res) on each
// axis. Every grid of the module (local 0.1 m, global 0.2 m) uses this anchoring, so a coarse voxel
// is exactly `ratio^3` fine voxels when the resolutions have an integer ratio.
#include <cmath>
#include <cstdint>

#include "irbl/geometry/types.hpp"

namespace irbl::map {

struct VoxelKey {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;
  friend constexpr bool operator==(const VoxelKey&, const VoxelKey&) = default;
};

/// Keys farther than this from the origin are refused (keeps every key difference inside int32).
inline constexpr double kMaxKeyMagnitude = 1 << 28;

/// floor(p / res) per axis. False (and *out untouched) for NaN/inf or coordinates too far out.
[[nodiscard]] inline bool key_of(const Vec3& p, double inv_res, VoxelKey* out) {
  const double fx = std::floor(p.x() * inv_res);
  const double fy = std::floor(p.y() * inv_res);
  const double fz = std::floor(p.z() * inv_res);
  // Written so that NaN fails every comparison.
  if (!(std::fabs(fx) < kMaxKeyMagnitude && std::fabs(fy) < kMaxKeyMagnitude &&
        std::fabs(fz) < kMaxKeyMagnitude)) {
    return false;
  }
  *out = VoxelKey{static_cast<std::int32_t>(fx), static_cast<std::int32_t>(fy), static_cast<std::int32_t>(fz)};
  return true;
}

/// Centre of voxel k.
[[nodiscard]] inline Vec3 center_of(const VoxelKey& k, double res) {
  return Vec3((static_cast<double>(k.x) + 0.5) * res, (static_cast<double>(k.y) + 0.5) * res,
              (static_cast<double>(k.z) + 0.5) * res);
}

[[nodiscard]] inline std::int32_t key_axis(const VoxelKey& k, int axis) {
  return axis == 0 ? k.x : (axis == 1 ? k.y : k.z);
}

[[nodiscard]] inline bool all_finite(const Vec3& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

}  // namespace irbl::map
