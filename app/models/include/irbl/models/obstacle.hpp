#pragma once
// The simulated world's obstacle primitives: vertical cylinders (trunks and poles), spheres
// (branches and canopy) and axis-aligned boxes (walls), with analytic ray intersection and exact
// signed distance. World (world.hpp) holds them and indexes them for queries.
#include <cstdint>
#include <limits>

#include "irbl/geometry/types.hpp"

namespace irbl::models {

enum class ObstacleKind : std::uint8_t { kCylinder = 0, kSphere = 1, kBox = 2 };

/// One primitive. Meaning of p0/p1 by kind:
///  - kCylinder: vertical; axis through (p0.x, p0.y), z from p0.z to p1.z (p1.x/y ignored), `radius`.
///  - kSphere:   centre p0, `radius` (p1 ignored).
///  - kBox:      axis-aligned, corners p0 (min) and p1 (max) (radius ignored).
/// reflectivity uses the Livox scale 0..255 (0..150 diffuse, 151..255 retro-reflective).
struct Obstacle {
  ObstacleKind kind = ObstacleKind::kCylinder;
  Vec3 p0 = Vec3::Zero();
  Vec3 p1 = Vec3::Zero();
  double radius = 0.0;
  double reflectivity = 30.0;

  static Obstacle cylinder(double x, double y, double z0, double z1, double r, double refl = 30.0);
  static Obstacle sphere(const Vec3& c, double r, double refl = 30.0);
  static Obstacle box(const Vec3& lo, const Vec3& hi, double refl = 30.0);

  /// Axis-aligned bounds of the primitive.
  void bounds(Vec3* lo, Vec3* hi) const;
};

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

/// Smallest t in (t_min, t_max] with o + t d on the surface of `ob`, or kNoHit. d need not be unit
/// length (t is then in units of |d|). Rays starting inside a primitive hit its inside surface.
double intersect_ray(const Obstacle& ob, const Vec3& o, const Vec3& d, double t_min, double t_max);
/// Signed Euclidean distance from p to the surface of `ob` (negative inside). Exact for all kinds.
double signed_distance(const Obstacle& ob, const Vec3& p);

}  // namespace irbl::models
