#pragma once
// Fallback for the obstacle set C (used when CellParams::obstacle_set = kSeparatingHalfSpaces, and
// as a simple independent construction in tests): greedy nearest-first separating planes.
//
// Each obstacle point o is a sphere of radius delta (the robot radius, configuration space as in
// CIRI). Repeatedly take the nearest remaining point o to p and add the plane tangent to its sphere,
// facing p:  n = (o - p)/||o - p||,  {q : n.q <= n.o - delta}. Every remaining point o' with
// n.o' >= n.o is then separated too (for q in the half-space, ||q - o'|| >= n.(o' - q) >= delta)
// and is dropped. Points whose sphere cannot reach S (||o - p|| >= r_s + delta) are ignored. So every
// q in S ∩ C is at distance >= delta from every point: safe by construction, like CIRI's output, but
// without the ellipsoid's directionality (the seed segment is not used).
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/polytope.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::cell {

enum class SeparationStatus : std::uint8_t {
  kOk,
  kInvalidInput,    ///< non-finite p, delta <= 0, or more than cap::kMaxObstaclePoints points
  kSeedInObstacle,  ///< some point is within delta of p: p itself is not collision-free
  kFaceCapacity,    ///< more planes needed than the polytope holds: C would not be safe
};

class SeparatingHalfSpaces {
 public:
  /// Appends the planes to `out` (which may already hold faces, e.g. bounds). Non-finite points are
  /// refused (kInvalidInput). `faces_added` counts the planes appended.
  [[nodiscard]] SeparationStatus build(const Vec3& p, std::span<const Vec3> points, double delta, double r_s,
                                       geom::Polytope& out, std::uint32_t& faces_added);

 private:
  StaticVector<std::uint32_t, cap::kMaxObstaclePoints> alive_;  // indices of not-yet-separated points
};

}  // namespace irbl::cell
