#pragma once
// The cell B = S ∩ A ∩ C (sec. III-A) as constraints: the ball S (centre p, radius r_s) and the
// half-spaces of A (CWVD, eqs. 1-3) and C (CIRI). Optionally restricted to the plane z = p.z
// (RBL-2D). B is convex, so membership and boundary distance are exact and cheap.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/halfspace.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::cell {

/// Faces of B: the polytope C (CIRI + its bounds) plus one CWVD face per neighbour.
inline constexpr std::size_t kMaxCellFaces = cap::kMaxPolytopeFaces + cap::kMaxNeighbours + 6;  // + geofence

struct CellRegion {
  Vec3 center = Vec3::Zero();  ///< robot position p (centre of S)
  double radius = 0.0;         ///< r_s (or less: CellDiagnostics::sensing_radius)
  bool planar = false;         ///< B restricted to the plane z = center.z
  StaticVector<geom::HalfSpace, kMaxCellFaces> faces;

  /// Inside S (closed, up to tol) and every face.
  [[nodiscard]] bool contains(const Vec3& q, double tol = 1e-9) const {
    if ((q - center).norm() > radius + tol) return false;
    if (planar && std::fabs(q.z() - center.z()) > std::max(tol, 1e-12)) return false;
    return within_faces(q, tol);
  }
  /// Inside every face (up to tol), S and the plane aside.
  [[nodiscard]] bool within_faces(const Vec3& q, double tol = 1e-9) const {
    for (const geom::HalfSpace& h : faces) {
      if (h.signed_distance(q) > tol) return false;
    }
    return true;
  }

  /// Distance from an interior point q to the boundary of B (eq. 6's ||c_B - p_dB||): the smallest
  /// of r_s - ||q - p|| and the face distances. For a convex intersection this is exact: the nearest
  /// point of any constraint's boundary is not interior to B, so the true distance is <= each term,
  /// and the closest boundary point lies on one constraint's boundary. In the planar case the faces
  /// are measured within the plane (distance to the face's trace line).
  [[nodiscard]] double boundary_distance(const Vec3& q) const {
    double best = radius - (q - center).norm();
    for (const geom::HalfSpace& h : faces) {
      double dist = -h.signed_distance(q);
      if (planar) {
        const double in_plane = std::hypot(h.n.x(), h.n.y());
        dist = in_plane > 1e-12 ? dist / in_plane : std::numeric_limits<double>::infinity();
      }
      best = std::min(best, dist);
    }
    return best;
  }
};

}  // namespace irbl::cell
