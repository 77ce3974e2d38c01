#pragma once
// RingDdaWalker: the free voxels of one LiDAR beam on a RingVoxelGrid, as storage indices.
//
// A beam from the sensor `o` (inside the window) to its end `end` clears the voxels it passes
// through, the end's own voxel excepted (that one is the return's), and only inside the window.
// The walker visits exactly those voxels in one of two directions:
//  - kOutward: from the sensor's voxel toward the end, stopping where the beam leaves the window;
//  - kInward: from the far end back to the sensor's voxel (included), for a caller that stops at
//    the first voxel an earlier beam already cleared (LocalMapConfig::early_stop_free_beams). A
//    beam that leaves the window starts at its last voxel inside, which is then visited.
//
// The traversal is DdaWalker's (dda.hpp): the same voxels in the same order as next_axis()/
// advance(), ties to the first axis. It runs on DdaWalker::raw() with one scalar per axis and
// moves the storage index by the axis' stride, wrapping at the ring's edge: this loop is the
// simulator's hottest, and per-axis arrays indexed by the step's axis kept its state in memory.
//
// Use: for (bool more = w.start(grid, o, end, res); more; more = w.advance()) visit(w.index());
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "irbl/map/dda.hpp"
#include "irbl/map/ring_voxel_grid.hpp"
#include "irbl/map/voxel_key.hpp"

namespace irbl::map {

/// Direction of a RingDdaWalker (see ring_dda.hpp).
enum class RingWalk : std::uint8_t { kOutward, kInward };

template <RingWalk kWalk, std::size_t NX, std::size_t NY, std::size_t NZ>
class RingDdaWalker {
 public:
  using Grid = RingVoxelGrid<NX, NY, NZ>;

  /// Positions the walker on the first voxel to visit; false when there is none (or the segment is
  /// not finite). `o` must lie inside the window.
  [[nodiscard]] bool start(const Grid& grid, const Vec3& o, const Vec3& end, double res) {
    if constexpr (kWalk == RingWalk::kOutward) {
      if (!load(o, end, res)) return false;
      // Steps left on each axis before the beam leaves the window.
      const std::array<std::int32_t, 3>& m = grid.window_min();
      wx_ = stx_ >= 0 ? m[0] + static_cast<std::int32_t>(NX) - 1 - k0_.x : k0_.x - m[0];
      wy_ = sty_ >= 0 ? m[1] + static_cast<std::int32_t>(NY) - 1 - k0_.y : k0_.y - m[1];
      wz_ = stz_ >= 0 ? m[2] + static_cast<std::int32_t>(NZ) - 1 - k0_.z : k0_.z - m[2];
      return tmin_ != kInf;  // no step: the sensor's voxel is the end's
    } else {
      Vec3 from = end;
      bool from_is_end = true;
      if (!clip_to_window(grid, o, end, res, &from, &from_is_end)) return false;
      if (!load(from, o, res)) return false;
      return from_is_end ? advance() : true;  // the end's voxel is the return's, not free
    }
  }

  /// Storage index of the current voxel.
  [[nodiscard]] std::size_t index() const { return static_cast<std::size_t>(idx_); }

  /// Moves to the next voxel to visit; false when the walk is over.
  bool advance() {
    constexpr bool kOut = kWalk == RingWalk::kOutward;
    if constexpr (!kOut) {
      if (tmin_ == kInf) return false;  // the sensor's voxel was the last
    }
    if (tx_ == tmin_) {
      if constexpr (kOut) {
        if (wx_-- == 0) return false;  // the next voxel is outside the window
      }
      tx_ = --rx_ == 0 ? kInf : tx_ + dtx_;
      ring_step(sx_, stx_, kNX, 1);
    } else if (ty_ == tmin_) {
      if constexpr (kOut) {
        if (wy_-- == 0) return false;
      }
      ty_ = --ry_ == 0 ? kInf : ty_ + dty_;
      ring_step(sy_, sty_, kNY, kNX);
    } else {
      if constexpr (kOut) {
        if (wz_-- == 0) return false;
      }
      tz_ = --rz_ == 0 ? kInf : tz_ + dtz_;
      ring_step(sz_, stz_, kNZ, static_cast<std::ptrdiff_t>(kNX) * kNY);
    }
    tmin_ = std::min(tx_, std::min(ty_, tz_));
    if constexpr (kOut) return tmin_ != kInf;  // no step left: this is the end's voxel
    return true;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr auto kNX = static_cast<std::int32_t>(NX);
  static constexpr auto kNY = static_cast<std::int32_t>(NY);
  static constexpr auto kNZ = static_cast<std::int32_t>(NZ);

  /// The DDA state of the segment [from, to] and its first voxel's slots and storage index.
  bool load(const Vec3& from, const Vec3& to, double res) {
    DdaWalker w;
    if (!w.init(from, to, res)) return false;
    k0_ = w.key();
    sx_ = static_cast<std::int32_t>(Grid::slot(k0_.x, NX));
    sy_ = static_cast<std::int32_t>(Grid::slot(k0_.y, NY));
    sz_ = static_cast<std::int32_t>(Grid::slot(k0_.z, NZ));
    idx_ = static_cast<std::ptrdiff_t>(Grid::index_of(k0_));
    const DdaWalker::Raw r = w.raw();
    tx_ = r.t_max[0];
    ty_ = r.t_max[1];
    tz_ = r.t_max[2];
    dtx_ = r.t_delta[0];
    dty_ = r.t_delta[1];
    dtz_ = r.t_delta[2];
    rx_ = r.remaining[0];
    ry_ = r.remaining[1];
    rz_ = r.remaining[2];
    stx_ = w.step(0);
    sty_ = w.step(1);
    stz_ = w.step(2);
    tmin_ = std::min(tx_, std::min(ty_, tz_));
    return true;
  }

  /// The inward walk's first point: `end`, or where the segment leaves the window's box, stepped
  /// inside past rounding at the box face (then *from_is_end = false). False when no point of the
  /// segment near the face is inside the window.
  static bool clip_to_window(const Grid& grid, const Vec3& o, const Vec3& end, double res, Vec3* from,
                             bool* from_is_end) {
    const std::array<std::int32_t, 3>& m = grid.window_min();
    const Vec3 d = end - o;
    double t_exit = 1.0;
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      if (d[a] == 0.0) continue;
      const double lo = static_cast<double>(m[ua]) * res;
      const double hi = static_cast<double>(m[ua] + static_cast<std::int32_t>(Grid::dim(a))) * res;
      t_exit = std::min(t_exit, ((d[a] > 0.0 ? hi : lo) - o[a]) / d[a]);
    }
    if (!(t_exit < 1.0)) return true;
    *from_is_end = false;
    const double inv_res = 1.0 / res;
    VoxelKey k{};
    double t = t_exit;
    for (int i = 0; i < 4; ++i) {
      t = std::max(0.0, t - res * 1e-3 * static_cast<double>(1 << (2 * i)) / std::max(d.norm(), 1e-12));
      *from = o + t * d;
      if (key_of(*from, inv_res, &k) && grid.in_window(k)) break;
    }
    return key_of(*from, inv_res, &k) && grid.in_window(k);
  }

  /// One step on one axis of the ring storage: slot s moves by st, wrapping at n, and the storage
  /// index by st * stride (the axis' stride in the value array).
  void ring_step(std::int32_t& s, std::int32_t st, std::int32_t n, std::ptrdiff_t stride) {
    s += st;
    idx_ += st * stride;
    if (s == n) {
      s = 0;
      idx_ -= n * stride;
    } else if (s < 0) {
      s = n - 1;
      idx_ += n * stride;
    }
  }

  VoxelKey k0_{};
  std::ptrdiff_t idx_ = 0;
  double tx_ = kInf, ty_ = kInf, tz_ = kInf, tmin_ = kInf;
  double dtx_ = kInf, dty_ = kInf, dtz_ = kInf;
  std::uint32_t rx_ = 0, ry_ = 0, rz_ = 0;
  std::int32_t sx_ = 0, sy_ = 0, sz_ = 0;
  std::int32_t stx_ = 0, sty_ = 0, stz_ = 0;
  std::int32_t wx_ = 0, wy_ = 0, wz_ = 0;  ///< kOutward: steps left per axis inside the window
};

}  // namespace irbl::map
