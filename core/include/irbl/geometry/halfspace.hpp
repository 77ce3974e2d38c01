#pragma once
// A closed half-space {q : n . q <= d}. Stored with a unit normal, so n . q - d is the signed
// Euclidean distance of q to the boundary plane (negative inside).
#include <cmath>

#include "irbl/geometry/types.hpp"

namespace irbl::geom {

struct HalfSpace {
  Vec3 n = Vec3::UnitX();  ///< outward unit normal
  double d = 0.0;          ///< offset: boundary is n . q = d

  /// Half-space through point `on_plane` with outward normal `normal` (any length > 0).
  /// Returns false (and leaves *out untouched) when the normal is zero or not finite.
  static bool from_point_normal(const Vec3& on_plane, const Vec3& normal, HalfSpace* out) {
    const double len = normal.norm();
    if (!(len > 1e-12) || !std::isfinite(len)) return false;
    out->n = normal / len;
    out->d = out->n.dot(on_plane);
    return true;
  }

  [[nodiscard]] double signed_distance(const Vec3& q) const { return n.dot(q) - d; }
  [[nodiscard]] bool contains(const Vec3& q, double tol = 0.0) const { return signed_distance(q) <= tol; }
  /// The ball of radius r about o lies outside: its centre is at least r beyond the plane. One
  /// relative tolerance for every user (a face built tangent to the ball must count).
  [[nodiscard]] bool excludes_ball(const Vec3& o, double r) const {
    return signed_distance(o) >= r * (1.0 - kTangentTolerance);
  }
  static constexpr double kTangentTolerance = 1e-9;
};

}  // namespace irbl::geom
