#pragma once
// Recovery when p itself is within delta (+ margin) of an obstacle point, so that no safe cell
// exists (CIRI and the separating planes both refuse a seed inside an obstacle sphere). The paper
// does not cover this state; holding there (p^D = p) leaves the robot inside the margin for good,
// and noise or odometry drift can carry it further in (measured in the forest of Table 4: a robot
// that braked into a trunk's margin crept from 0.49 to 0.45 m of it over 15 s while holding).
//
// The escape target moves p along the repulsion of the points closer than R = radius + clearance,
//   n = sum_o (p - o)/||p - o|| (R - ||p - o||),     e = p + s n/||n||,
// with s the smallest step that puts every one of those points R away from e (per point the root
// of ||p + s n^ - o||^2 = R^2). It is refused (hold instead) when the points surround p (n ~ 0),
// when s exceeds max_step, when e comes closer than `radius` to any point, or when e leaves a
// keep-in face (CWVD, geofence) that p satisfies: the escape never trades an obstacle for a
// neighbour or the geofence.
#include <span>

#include "irbl/geometry/halfspace.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

struct EscapeResult {
  bool found = false;       ///< target is a valid escape (else hold)
  Vec3 target = Vec3::Zero();
  double clearance = 0.0;   ///< distance from p to the nearest point (before the escape)
};

/// Distances are 3D, as in CIRI's seed test. `planar`: the escape moves in the plane z = p.z
/// (RBL-2D, planar FoV).
[[nodiscard]] EscapeResult obstacle_escape(const Vec3& p, std::span<const Vec3> points, double radius,
                                           double clearance, double max_step, bool planar,
                                           std::span<const geom::HalfSpace> keep_in);

}  // namespace irbl::cell
