#pragma once
// TravelWorld over a voxel map, so tau (eq. 8) can be computed on a built map. Occupied voxels are
// solid axis-aligned cubes; unknown and free voxels, and space outside the map, are free (use
// region_is_boundary in TraversabilityConfig for walls).
//
// sphere_free checks every occupied voxel of the sphere's bounding box by exact point-box
// distance. free_travel marches along the ray with step min(res, delta)/4 (at least res/8) and
// refines the first contact by bisection to 1e-4 m; a contact shorter than one step (a grazing
// touch of a cube corner) can be missed.
//
// Map requirements: resolution(), key_of_point(const Vec3&, VoxelKey*), is_occupied(const VoxelKey&).
#include <algorithm>
#include <cmath>

#include "irbl/map/traversability.hpp"
#include "irbl/map/voxel_key.hpp"

namespace irbl::map {

template <typename Map>
class VoxelTravelWorld final : public TravelWorld {
 public:
  explicit VoxelTravelWorld(const Map& map) : map_(map) {}

  [[nodiscard]] bool sphere_free(const Vec3& p, double delta) const override {
    if (!all_finite(p)) return false;
    const double res = map_.resolution();
    VoxelKey lo{};
    VoxelKey hi{};
    if (!map_.key_of_point(p - Vec3::Constant(delta), &lo) || !map_.key_of_point(p + Vec3::Constant(delta), &hi)) {
      return false;
    }
    const double d2 = delta * delta;
    for (std::int32_t z = lo.z; z <= hi.z; ++z)
      for (std::int32_t y = lo.y; y <= hi.y; ++y)
        for (std::int32_t x = lo.x; x <= hi.x; ++x) {
          const VoxelKey k{x, y, z};
          if (!map_.is_occupied(k)) continue;
          const Vec3 bmin(static_cast<double>(x) * res, static_cast<double>(y) * res, static_cast<double>(z) * res);
          const Vec3 bmax = bmin + Vec3::Constant(res);
          const double g2 = (bmin - p).cwiseMax(p - bmax).cwiseMax(0.0).squaredNorm();
          if (g2 < d2 || (delta == 0.0 && g2 == 0.0)) return false;
        }
    return true;
  }

  [[nodiscard]] double free_travel(const Vec3& p, const Vec3& dir, double delta, double max_travel) const override {
    const double res = map_.resolution();
    const double h = std::max(std::min(res, delta) / 4.0, res / 8.0);
    double free_s = 0.0;
    for (double s = h;; s += h) {
      const double sc = std::min(s, max_travel);
      if (!sphere_free(p + sc * dir, delta)) {
        double a = free_s;
        double b = sc;
        while (b - a > 1e-4) {
          const double m = 0.5 * (a + b);
          (sphere_free(p + m * dir, delta) ? a : b) = m;
        }
        return a;
      }
      free_s = sc;
      if (sc >= max_travel) return max_travel;
    }
  }

 private:
  const Map& map_;
};

}  // namespace irbl::map
