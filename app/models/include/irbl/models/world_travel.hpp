#pragma once
// Adapter: the simulator's World as the map module's irbl::map::TravelWorld, so the core's
// traversability() (eq. 8, core/include/irbl/map/traversability.hpp) measures tau on the exact
// analytic obstacles. Header-only: irbl_hal_sim does not link the map objects; a user of this
// header links irbl_core_map (or irbl_core).
#include "irbl/map/traversability.hpp"
#include "irbl/models/traversability_mc.hpp"
#include "irbl/models/world.hpp"

namespace irbl::models {

class WorldTravel final : public irbl::map::TravelWorld {
 public:
  /// include_ground: the ground plane also stops the robot (for 3-D direction sampling).
  explicit WorldTravel(const World& world, bool include_ground = false) : world_(world), ground_(include_ground) {}
  [[nodiscard]] bool sphere_free(const Vec3& p, double delta) const override {
    if (ground_ && world_.ground_enabled() && p.z() - world_.ground_z() < delta) return false;
    return world_.distance(p, delta + 1.0) >= delta;
  }
  [[nodiscard]] double free_travel(const Vec3& p, const Vec3& dir, double delta, double max_travel) const override {
    return free_travel_distance(world_, p, dir, delta, max_travel, ground_);
  }

 private:
  const World& world_;
  bool ground_;
};

/// The map-module config equivalent to a TauConfig (box region, no walls, same cap, same estimator;
/// the map module has no disc region).
inline irbl::map::TraversabilityConfig to_map_config(const TauConfig& c) {
  irbl::map::TraversabilityConfig m;
  m.region_min = c.region_lo;
  m.region_max = c.region_hi;
  m.delta = c.delta;
  m.trials = static_cast<std::size_t>(c.trials);
  m.seed = c.seed;
  m.max_travel = c.cap;
  m.region_is_boundary = false;
  m.estimator =
      c.censor_at_region_edge ? irbl::map::TauEstimator::kCensoredAtRegion : irbl::map::TauEstimator::kSampleMean;
  m.directions = c.planar ? irbl::map::DirectionSampling::kHorizontal : irbl::map::DirectionSampling::kSphere;
  return m;
}

}  // namespace irbl::models
