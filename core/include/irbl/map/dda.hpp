#pragma once
// 3D DDA voxel traversal (Amanatides & Woo 1987) over the world-anchored lattice of voxel_key.hpp.
// The walker visits every voxel the segment [from, to] passes through, in order, starting in
// key(from) and ending exactly in key(to): each axis is allowed exactly |key(to) - key(from)| steps,
// so rounding can never make it overshoot or loop.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "irbl/map/voxel_key.hpp"

namespace irbl::map {

class DdaWalker {
 public:
  /// False (walker unusable) when an end point is not finite or out of key range.
  [[nodiscard]] bool init(const Vec3& from, const Vec3& to, double res) {
    const double inv = 1.0 / res;
    VoxelKey end{};
    if (!key_of(from, inv, &key_) || !key_of(to, inv, &end)) return false;
    const Vec3 d = to - from;
    const std::array<std::int32_t, 3> k0{key_.x, key_.y, key_.z};
    const std::array<std::int32_t, 3> k1{end.x, end.y, end.z};
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const std::int32_t n = k1[ua] - k0[ua];
      remaining_[ua] = static_cast<std::uint32_t>(std::abs(n));
      step_[ua] = n > 0 ? 1 : (n < 0 ? -1 : 0);
      const double da = d[a];
      if (n == 0 || da == 0.0) {
        t_max_[ua] = kInf;
        t_delta_[ua] = kInf;
        remaining_[ua] = 0;
        step_[ua] = 0;
        continue;
      }
      // Parameter t in [0, 1] along the segment where the next boundary on this axis is crossed.
      const double boundary = (static_cast<double>(k0[ua]) + (step_[ua] > 0 ? 1.0 : 0.0)) * res;
      t_max_[ua] = (boundary - from[a]) / da;
      t_delta_[ua] = res / std::fabs(da);
    }
    return true;
  }

  [[nodiscard]] const VoxelKey& key() const { return key_; }

  /// Axis (0, 1, 2) of the next step, or -1 when the end voxel has been reached.
  [[nodiscard]] int next_axis() const {
    int best = -1;
    double t = kInf;
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      if (remaining_[ua] != 0 && (best < 0 || t_max_[ua] < t)) {
        best = a;
        t = t_max_[ua];
      }
    }
    return best;
  }

  /// Takes the step on `axis` (from next_axis()); returns the step sign (+1/-1).
  std::int32_t advance(int axis) {
    const auto ua = static_cast<std::size_t>(axis);
    const std::int32_t s = step_[ua];
    if (axis == 0) key_.x += s;
    if (axis == 1) key_.y += s;
    if (axis == 2) key_.z += s;
    t_max_[ua] += t_delta_[ua];
    --remaining_[ua];
    return s;
  }

  /// Voxels still to visit after the current one.
  [[nodiscard]] std::uint32_t steps_left() const { return remaining_[0] + remaining_[1] + remaining_[2]; }
  [[nodiscard]] std::int32_t step(int axis) const { return step_[static_cast<std::size_t>(axis)]; }

  /// The walk's state after init(), for a caller's own inner loop (RingDdaWalker, ring_dda.hpp): per axis
  /// the parameter of the next boundary, its increment and the steps allowed. An axis with no steps
  /// has t_max = +inf, so the next axis is the first smallest t_max, as next_axis() picks it.
  struct Raw {
    std::array<double, 3> t_max;
    std::array<double, 3> t_delta;
    std::array<std::uint32_t, 3> remaining;
  };
  [[nodiscard]] Raw raw() const {
    Raw r{t_max_, t_delta_, remaining_};
    for (std::size_t a = 0; a < 3; ++a) {
      if (r.remaining[a] == 0) r.t_max[a] = kInf;
    }
    return r;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  VoxelKey key_{};
  std::array<double, 3> t_max_{};
  std::array<double, 3> t_delta_{};
  std::array<std::int32_t, 3> step_{};
  std::array<std::uint32_t, 3> remaining_{};
};

/// Calls visit(const VoxelKey&) for each voxel of the segment in order; visit returns false to stop.
/// Returns false when the segment is not finite (nothing visited), true otherwise.
template <typename Visit>
[[nodiscard]] bool cast_ray(const Vec3& from, const Vec3& to, double res, Visit&& visit) {
  DdaWalker w;
  if (!w.init(from, to, res)) return false;
  if (!visit(w.key())) return true;
  for (int a = w.next_axis(); a >= 0; a = w.next_axis()) {
    w.advance(a);
    if (!visit(w.key())) return true;
  }
  return true;
}

}  // namespace irbl::map
