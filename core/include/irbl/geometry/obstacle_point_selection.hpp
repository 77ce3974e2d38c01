#pragma once
// Bounded obstacle points for CIRI: crop a cloud to the ball (center, radius)
// (the caller passes r_s + delta), voxel down-sample, and keep at most cap::kMaxObstaclePoints.
//
// Voxel down-sampling keeps, per voxel, the input point NEAREST to the centre (not the voxel
// centroid): the representative is a real measured point and the globally closest obstacle point
// always survives. When more than kMaxObstaclePoints voxels remain, the nearest are kept
// (std::nth_element on (squared distance, index) pairs in a fixed array): again the closest
// obstacle is never dropped. Fixed memory: an open-addressing voxel table with generation stamps
// (no clearing per call). Construct once at init (~1.3 MB: heap-allocate it at init).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/types.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::geom {

enum class PointSelectionStatus : std::uint8_t {
  kOk = 0,
  kInvalidInput,   ///< NaN/inf centre, radius <= 0 or voxel size < 0: output empty
  kVoxelCapacity,  ///< more than cap::kMaxSelectionVoxels distinct voxels: points of new voxels
                   ///< past that were dropped (counted in dropped_voxel_capacity)
};

struct PointSelectionResult {
  std::size_t input = 0;                   ///< points given
  std::size_t non_finite = 0;              ///< NaN/inf points skipped
  std::size_t outside_ball = 0;            ///< points farther than radius from the centre
  std::size_t merged_in_voxels = 0;        ///< points replaced by a nearer point of their voxel
  std::size_t dropped_voxel_capacity = 0;  ///< points lost to a full voxel table (kVoxelCapacity)
  std::size_t dropped_far = 0;             ///< voxel representatives beyond the kMaxObstaclePoints nearest
  std::size_t kept = 0;                    ///< points written to the output
  double farthest_kept = 0.0;              ///< distance of the farthest kept point to the centre
  PointSelectionStatus status = PointSelectionStatus::kOk;
};

using ObstaclePoints = StaticVector<Vec3, cap::kMaxObstaclePoints>;

class ObstaclePointSelector {
 public:
  /// voxel_size = 0 disables down-sampling (exact duplicates are then kept as they are).
  [[nodiscard]] PointSelectionStatus select(std::span<const Vec3> cloud, const Vec3& center, double radius,
                                            double voxel_size, ObstaclePoints& out, PointSelectionResult& result);

 private:
  static constexpr std::size_t kSlots = 2 * cap::kMaxSelectionVoxels;  // power of two
  static_assert((kSlots & (kSlots - 1)) == 0, "voxel table size must be a power of two");

  struct Slot {
    std::uint64_t key = 0;
    std::uint32_t generation = 0;
    std::uint32_t rep = 0;  ///< index into reps_
  };
  struct Rep {
    Vec3 p;
    double dist2;
  };
  std::array<Slot, kSlots> table_{};
  std::array<Rep, cap::kMaxSelectionVoxels> reps_{};
  std::array<std::uint32_t, cap::kMaxSelectionVoxels> order_{};
  std::uint32_t generation_ = 0;
};

}  // namespace irbl::geom
