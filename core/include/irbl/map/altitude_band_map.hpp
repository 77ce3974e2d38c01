#pragma once
// A planner's view of a map restricted to an altitude band: voxels whose centre lies outside
// [z_min, z_max] read as outside the map, so A* and its path checks (classify) never leave the
// band. The flight stack's geofence keeps the cell between a floor and a ceiling; a path over the
// canopy at 5.9 m or under branches at 0.9 m (measured in the Table 1 clutter with a 0.8-5 m fence)
// puts the moving waypoint where the cell cannot follow, and the robot hovers under it.
// The band always holds the voxels of `start` and `goal`, so that a robot below the floor (take-off)
// or a goal outside it still plans.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "irbl/geometry/types.hpp"
#include "irbl/map/map_types.hpp"
#include "irbl/map/voxel_key.hpp"

namespace irbl::map {

template <typename Map>
class AltitudeBandMap {
 public:
  /// z_min > z_max (or NaN) gives no band: every voxel as in `map`.
  AltitudeBandMap(const Map& map, double z_min, double z_max, const Vec3& start, const Vec3& goal) : map_(map) {
    if (!(z_min <= z_max)) return;
    const double res = map.resolution();
    // Voxel kz has centre (kz + 0.5) res: in the band when z_min <= centre <= z_max.
    const double lo = std::ceil(z_min / res - 0.5);
    const double hi = std::floor(z_max / res - 0.5);
    if (!(std::fabs(lo) < 1e9 && std::fabs(hi) < 1e9)) return;
    kz_min_ = static_cast<std::int32_t>(lo);
    kz_max_ = static_cast<std::int32_t>(hi);
    VoxelKey k{};
    if (map.key_of_point(start, &k)) extend(k.z);
    if (map.key_of_point(goal, &k)) extend(k.z);
    banded_ = true;
  }

  [[nodiscard]] double resolution() const { return map_.resolution(); }
  [[nodiscard]] bool key_of_point(const Vec3& p, VoxelKey* k) const { return map_.key_of_point(p, k); }
  [[nodiscard]] CellClass classify(const VoxelKey& k) const {
    if (banded_ && (k.z < kz_min_ || k.z > kz_max_)) return CellClass::kOutside;
    return map_.classify(k);
  }

 private:
  void extend(std::int32_t kz) {
    kz_min_ = std::min(kz_min_, kz);
    kz_max_ = std::max(kz_max_, kz);
  }

  const Map& map_;
  bool banded_ = false;
  std::int32_t kz_min_ = 0;
  std::int32_t kz_max_ = 0;
};

}  // namespace irbl::map
