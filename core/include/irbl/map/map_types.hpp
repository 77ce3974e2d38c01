#pragma once
// Vocabulary shared by the map module: voxel states, typed statuses, neighbour spheres.
#include <cstdint>

#include "irbl/geometry/types.hpp"

namespace irbl::map {

enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Outcome of a map operation. Every failure leaves the map unchanged or consistently partial.
enum class MapStatus : std::uint8_t {
  kOk = 0,
  kBadConfig,        ///< construction parameters invalid: the map refuses every operation
  kBadInput,         ///< NaN/inf or out-of-key-range coordinates, non-positive radius
  kSensorOutsideMap, ///< scan origin outside the local window: nothing inserted (recenter first)
  kOutsideMap,       ///< key or query region outside the grid
  kTruncated,        ///< more results than output capacity: the nearest were kept
  kPoolExhausted,    ///< global map block pool full: some updates were dropped
  kResolutionMismatch,  ///< global resolution is not an integer multiple of the local one
};

constexpr const char* to_string(MapStatus s) {
  switch (s) {
    case MapStatus::kOk: return "ok";
    case MapStatus::kBadConfig: return "bad_config";
    case MapStatus::kBadInput: return "bad_input";
    case MapStatus::kSensorOutsideMap: return "sensor_outside_map";
    case MapStatus::kOutsideMap: return "outside_map";
    case MapStatus::kTruncated: return "truncated";
    case MapStatus::kPoolExhausted: return "pool_exhausted";
    case MapStatus::kResolutionMismatch: return "resolution_mismatch";
  }
  return "unknown";
}

/// A known neighbour robot (position and radius): LiDAR returns inside it are not obstacles.
struct NeighbourSphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

/// How the planner sees one voxel of the global map.
enum class CellClass : std::uint8_t {
  kOutside = 0,  ///< beyond the mapped area: never entered
  kBlocked,      ///< occupied, or within the inflation radius of an occupied voxel
  kUnknown,      ///< never observed: traversable at a cost
  kFree,         ///< observed free
};

}  // namespace irbl::map
