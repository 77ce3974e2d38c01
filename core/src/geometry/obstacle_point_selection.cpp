// Crop + voxel down-sample + nearest-K of an obstacle cloud, fixed memory.
#include "irbl/geometry/obstacle_point_selection.hpp"

#include <algorithm>
#include <cmath>

namespace irbl::geom {
namespace {

// 21 bits per axis, offset so negative indices pack; cells farther than 2^20 voxels from the
// centre cannot occur (points are inside the ball first).
std::uint64_t voxel_key(const Vec3& p, const Vec3& center, double inv_voxel) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double cell = std::floor((p[a] - center[a]) * inv_voxel);
    const auto i = static_cast<std::int64_t>(cell) + (std::int64_t{1} << 20);
    key = (key << 21) | (static_cast<std::uint64_t>(i) & ((std::uint64_t{1} << 21) - 1));
  }
  return key;
}

std::uint64_t mix(std::uint64_t k) {  // splitmix64 finaliser
  k ^= k >> 30;
  k *= 0xBF58476D1CE4E5B9ull;
  k ^= k >> 27;
  k *= 0x94D049BB133111EBull;
  k ^= k >> 31;
  return k;
}

}  // namespace

PointSelectionStatus ObstaclePointSelector::select(std::span<const Vec3> cloud, const Vec3& center, double radius,
                                                   double voxel_size, ObstaclePoints& out,
                                                   PointSelectionResult& result) {
  out.clear();
  result = PointSelectionResult{};
  result.input = cloud.size();
  if (!center.allFinite() || !(radius > 0.0) || !std::isfinite(radius) || !(voxel_size >= 0.0) ||
      !std::isfinite(voxel_size)) {
    result.status = PointSelectionStatus::kInvalidInput;
    return result.status;
  }
  // Voxel indices must fit 21 bits: coarser voxels are always fine, finer ones are refused.
  const bool voxelise = voxel_size > 0.0;
  if (voxelise && radius / voxel_size > static_cast<double>(1u << 19)) {
    result.status = PointSelectionStatus::kInvalidInput;
    return result.status;
  }
  const double inv_voxel = voxelise ? 1.0 / voxel_size : 0.0;
  const double r2 = radius * radius;
  ++generation_;
  if (generation_ == 0) {  // wrapped: stale stamps could alias, clear once every 2^32 calls
    for (Slot& s : table_) s.generation = 0;
    generation_ = 1;
  }
  std::size_t n_reps = 0;
  for (const Vec3& p : cloud) {
    if (!p.allFinite()) {
      ++result.non_finite;
      continue;
    }
    const double d2 = (p - center).squaredNorm();
    if (d2 > r2) {
      ++result.outside_ball;
      continue;
    }
    if (!voxelise) {
      if (n_reps == reps_.size()) {
        ++result.dropped_voxel_capacity;
        continue;
      }
      reps_[n_reps++] = Rep{p, d2};
      continue;
    }
    const std::uint64_t key = voxel_key(p, center, inv_voxel);
    std::size_t slot = static_cast<std::size_t>(mix(key)) & (kSlots - 1);
    while (true) {
      Slot& s = table_[slot];
      if (s.generation != generation_) {  // empty: new voxel
        if (n_reps == reps_.size()) {
          ++result.dropped_voxel_capacity;
          break;
        }
        s.generation = generation_;
        s.key = key;
        s.rep = static_cast<std::uint32_t>(n_reps);
        reps_[n_reps++] = Rep{p, d2};
        break;
      }
      if (s.key == key) {
        ++result.merged_in_voxels;
        Rep& r = reps_[s.rep];
        if (d2 < r.dist2) r = Rep{p, d2};
        break;
      }
      slot = (slot + 1) & (kSlots - 1);  // linear probing; the table is at most half full
    }
  }
  for (std::size_t i = 0; i < n_reps; ++i) order_[i] = static_cast<std::uint32_t>(i);
  std::size_t keep = n_reps;
  if (n_reps > cap::kMaxObstaclePoints) {
    keep = cap::kMaxObstaclePoints;
    auto nearer = [this](std::uint32_t a, std::uint32_t b) { return reps_[a].dist2 < reps_[b].dist2; };
    std::nth_element(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(keep),
                     order_.begin() + static_cast<std::ptrdiff_t>(n_reps), nearer);
    result.dropped_far = n_reps - keep;
  }
  double far2 = 0.0;
  for (std::size_t i = 0; i < keep; ++i) {
    const Rep& r = reps_[order_[i]];
    (void)out.push_back(r.p);
    far2 = std::max(far2, r.dist2);
  }
  result.kept = keep;
  result.farthest_kept = std::sqrt(far2);
  result.status = result.dropped_voxel_capacity > 0 ? PointSelectionStatus::kVoxelCapacity : PointSelectionStatus::kOk;
  return result.status;
}

}  // namespace irbl::geom
