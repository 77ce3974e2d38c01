#pragma once
// Traversability tau (paper eq. 8; de Cubber's definition, paper sec. V): the mean straight-line
// collision-free distance of a sphere robot of radius delta over n random trials,
//   tau = (1/n) sum_l d_l.
//
// Sampling (documented choice, report it with every tau):
//  - starts: uniform in the box [region_min, region_max], by rejection: a draw is kept only when
//    the robot sphere there is collision-free (world.sphere_free) and, with region_is_boundary,
//    lies inside the box shrunk by delta. Rejected draws are counted; after max_start_attempts in
//    one trial the call fails with kNoFreeStart.
//  - directions: uniform on the unit sphere (kSphere) or on the horizontal circle (kHorizontal),
//    independent of the start.
//  - travel: world.free_travel(start, dir, delta, max_travel); with region_is_boundary the box
//    walls are obstacles too (travel stops when the sphere touches them). Travel is capped at
//    max_travel (open worlds have infinite rays): trials that hit the cap are counted.
//  - estimator: kSampleMean is eq. (8) as written, (1/n) sum d_l. kCensoredAtRegion reads the
//    region as the obstacle field of a larger forest: a trial also ends where the robot centre
//    leaves the box (or at max_travel) and counts as censored, not as a contact, and
//    tau = sum d_l / (number of trials that ended in contact), the maximum-likelihood mean of an
//    exponential free path under right censoring. For obstacles placed at random (a Boolean model)
//    the free path from a random free point is exactly exponential, so this is the field's mean free
//    path, independent of the field's size; the sample mean instead counts every ray that leaves a
//    finite field at max_travel and so reads a dense field as open near its edges.
//  - random numbers: Xoshiro256 (random.hpp) from `seed`; the same seed gives the same tau on every
//    platform.
//
// The world is abstract (TravelWorld) so the simulator plugs in its analytic obstacles and a map
// plugs in voxels (voxel_travel_world.hpp).
#include <cstddef>
#include <cstdint>

#include "irbl/geometry/types.hpp"

namespace irbl::map {

class TravelWorld {
 public:
  virtual ~TravelWorld() = default;
  /// True when a sphere of radius delta centred at p touches no obstacle.
  [[nodiscard]] virtual bool sphere_free(const Vec3& p, double delta) const = 0;
  /// Distance the sphere (radius delta, free at p) moves along unit `dir` before it first touches
  /// an obstacle; max_travel when it does not within that distance.
  [[nodiscard]] virtual double free_travel(const Vec3& p, const Vec3& dir, double delta, double max_travel) const = 0;

 protected:
  TravelWorld() = default;
  TravelWorld(const TravelWorld&) = default;
  TravelWorld& operator=(const TravelWorld&) = default;
};

enum class DirectionSampling : std::uint8_t { kSphere = 0, kHorizontal };
enum class TauEstimator : std::uint8_t { kSampleMean = 0, kCensoredAtRegion };

struct TraversabilityConfig {
  Vec3 region_min = Vec3::Zero();
  Vec3 region_max = Vec3::Ones();
  double delta = 0.3;          ///< robot radius [m]
  std::size_t trials = 1000;   ///< n
  std::uint64_t seed = 1;
  double max_travel = 100.0;   ///< [m] cap on one trial's travel
  bool region_is_boundary = true;  ///< box walls stop the robot (the world's extent); kSampleMean only
  TauEstimator estimator = TauEstimator::kSampleMean;
  DirectionSampling directions = DirectionSampling::kSphere;
  std::size_t max_start_attempts = 10000;  ///< per trial
};

enum class TraversabilityStatus : std::uint8_t {
  kOk = 0,
  kBadInput,     ///< non-finite/empty region, delta < 0, trials == 0, max_travel <= 0
  kNoFreeStart,  ///< no collision-free start found within max_start_attempts
};

struct TraversabilityResult {
  TraversabilityStatus status = TraversabilityStatus::kBadInput;
  double tau = 0.0;              ///< mean travel [m]; +inf for kCensoredAtRegion with no contact
  double std_error = 0.0;        ///< sample standard deviation / sqrt(n) (censored: tau / sqrt(contacts))
  std::size_t trials = 0;        ///< completed trials
  std::size_t rejected_starts = 0;
  std::size_t capped = 0;        ///< trials that reached max_travel
  std::size_t contacts = 0;      ///< trials that ended touching an obstacle (or a wall)
};

[[nodiscard]] TraversabilityResult traversability(const TravelWorld& world, const TraversabilityConfig& cfg);

/// Distance a sphere of radius delta at p (inside the box shrunk by delta) moves along unit dir
/// before touching a wall of [lo, hi]. Exposed for worlds and tests.
[[nodiscard]] double box_exit_distance(const Vec3& lo, const Vec3& hi, const Vec3& p, const Vec3& dir, double delta);

}  // namespace irbl::map
