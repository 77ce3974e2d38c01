#pragma once
// RayFan: the obstacles one LiDAR frame can hit, binned by the azimuth under which its origin sees
// them, so each ray of the frame tests only the obstacles of its azimuth bin instead of walking the
// world's 3-D grid (World::raycast). A frame's 4,000 rays share one origin: the bins are built once
// per frame from each obstacle's x-y bounding circle, and a bin lists its obstacles nearest first,
// so a ray stops at the first one that cannot beat the hit it has. The hit is World::raycast's (the
// smallest t of all obstacles and the ground; only two surfaces at exactly the same t may resolve
// to the other one). In a crossing with 30-70 obstacles most of a 40 m grid walk crossed empty
// cells; the bins skip them.
//
// Fixed memory, no allocation: a frame whose obstacles do not fit (kMaxObstacles within reach,
// kMaxItems bin entries) is not binned, and raycast() falls back to World::raycast (same hits).
#include <array>
#include <cstddef>
#include <cstdint>

#include "irbl/geometry/types.hpp"
#include "irbl/models/world.hpp"

namespace irbl::models {

class RayFan {
 public:
  static constexpr std::size_t kBins = 256;           ///< over the full circle (pseudo-angle bins)
  static constexpr std::size_t kMaxObstacles = 4096;  ///< within reach of one frame
  static constexpr std::size_t kMaxItems = 1u << 16;  ///< bin entries of one frame
  static_assert(kBins <= 256 && kMaxObstacles <= 65536, "first_bin_ and items_ are 8- and 16-bit");

  /// Bins the obstacles of `world` that a ray from `origin` no longer than `reach` can hit.
  void build(const World& world, const Vec3& origin, double reach);
  /// Nearest hit of origin + t d, t in (t_min, t_max], d unit length (as World::raycast).
  [[nodiscard]] RayHit raycast(const World& world, const Vec3& d, double t_max, double t_min = 0.0) const;
  /// False when the last build() did not fit (raycast() then walks the world's grid).
  [[nodiscard]] bool binned() const { return binned_; }
  [[nodiscard]] std::size_t items() const { return n_items_; }

 private:
  struct Candidate {
    double near;  ///< lower bound of any hit's t: x-y distance to the bounding circle
    double cx, cy, r;
    std::uint32_t index;
  };
  [[nodiscard]] double raycast_obstacles(const World& world, const Vec3& d, double t_min, double t_max,
                                         int* which) const;

  Vec3 origin_ = Vec3::Zero();
  double reach_ = 0.0;
  bool binned_ = false;
  std::size_t n_candidates_ = 0;
  std::size_t n_items_ = 0;
  std::array<Candidate, kMaxObstacles> candidates_{};
  std::array<std::uint32_t, kBins + 1> bin_start_{};
  std::array<std::uint16_t, kMaxItems> items_{};  // candidate positions (nearest first per bin)
  std::array<std::uint32_t, kBins> fill_{};
  std::array<std::uint8_t, kMaxObstacles> first_bin_{};
  std::array<std::uint16_t, kMaxObstacles> bin_count_{};
};

}  // namespace irbl::models
