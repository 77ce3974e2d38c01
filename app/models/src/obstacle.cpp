// The primitives' bounds, ray intersections and signed distances.
#include "irbl/models/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace irbl::models {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

inline void take(double t, double t_min, double t_max, double* best) {
  if (t > t_min && t <= t_max && t < *best) *best = t;
}
}  // namespace

Obstacle Obstacle::cylinder(double x, double y, double z0, double z1, double r, double refl) {
  Obstacle o;
  o.kind = ObstacleKind::kCylinder;
  o.p0 = Vec3(x, y, std::min(z0, z1));
  o.p1 = Vec3(x, y, std::max(z0, z1));
  o.radius = r;
  o.reflectivity = refl;
  return o;
}

Obstacle Obstacle::sphere(const Vec3& c, double r, double refl) {
  Obstacle o;
  o.kind = ObstacleKind::kSphere;
  o.p0 = c;
  o.p1 = c;
  o.radius = r;
  o.reflectivity = refl;
  return o;
}

Obstacle Obstacle::box(const Vec3& lo, const Vec3& hi, double refl) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.p0 = lo.cwiseMin(hi);
  o.p1 = lo.cwiseMax(hi);
  o.reflectivity = refl;
  return o;
}

void Obstacle::bounds(Vec3* lo, Vec3* hi) const {
  switch (kind) {
    case ObstacleKind::kCylinder:
      *lo = Vec3(p0.x() - radius, p0.y() - radius, p0.z());
      *hi = Vec3(p0.x() + radius, p0.y() + radius, p1.z());
      return;
    case ObstacleKind::kSphere:
      *lo = p0 - Vec3::Constant(radius);
      *hi = p0 + Vec3::Constant(radius);
      return;
    case ObstacleKind::kBox:
      *lo = p0;
      *hi = p1;
      return;
  }
}

double intersect_ray(const Obstacle& ob, const Vec3& o, const Vec3& d, double t_min, double t_max) {
  double best = kInf;
  switch (ob.kind) {
    case ObstacleKind::kCylinder: {
      const double ox = o.x() - ob.p0.x();
      const double oy = o.y() - ob.p0.y();
      const double r2 = ob.radius * ob.radius;
      const double a = d.x() * d.x() + d.y() * d.y();
      if (a > 0.0) {                               // side wall: |o_xy + t d_xy - c| = r
        const double b = ox * d.x() + oy * d.y();  // half of the usual b
        const double c = ox * ox + oy * oy - r2;
        const double disc = b * b - a * c;
        if (disc >= 0.0) {
          const double s = std::sqrt(disc);
          for (const double t : {(-b - s) / a, (-b + s) / a}) {
            const double z = o.z() + t * d.z();
            if (z >= ob.p0.z() && z <= ob.p1.z()) take(t, t_min, t_max, &best);
          }
        }
      }
      if (d.z() != 0.0) {  // end caps
        for (const double zc : {ob.p0.z(), ob.p1.z()}) {
          const double t = (zc - o.z()) / d.z();
          const double x = ox + t * d.x();
          const double y = oy + t * d.y();
          if (x * x + y * y <= r2) take(t, t_min, t_max, &best);
        }
      }
      return best;
    }
    case ObstacleKind::kSphere: {
      const Vec3 oc = o - ob.p0;
      const double a = d.squaredNorm();
      if (!(a > 0.0)) return kInf;
      const double b = oc.dot(d);
      const double c = oc.squaredNorm() - ob.radius * ob.radius;
      const double disc = b * b - a * c;
      if (disc < 0.0) return kInf;
      const double s = std::sqrt(disc);
      take((-b - s) / a, t_min, t_max, &best);
      if (best == kInf) take((-b + s) / a, t_min, t_max, &best);
      return best;
    }
    case ObstacleKind::kBox: {
      double t_near = -kInf;
      double t_far = kInf;
      for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
          if (o[k] < ob.p0[k] || o[k] > ob.p1[k]) return kInf;
          continue;
        }
        double t0 = (ob.p0[k] - o[k]) / d[k];
        double t1 = (ob.p1[k] - o[k]) / d[k];
        if (t0 > t1) std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
      }
      if (t_near > t_far) return kInf;
      take(t_near, t_min, t_max, &best);
      if (best == kInf) take(t_far, t_min, t_max, &best);
      return best;
    }
  }
  return kInf;
}

double signed_distance(const Obstacle& ob, const Vec3& p) {
  switch (ob.kind) {
    case ObstacleKind::kCylinder: {
      // sqrt, not std::hypot: hypot's overflow care was a third of a table run's world generation.
      const double ex = p.x() - ob.p0.x(), ey = p.y() - ob.p0.y();
      const double dr = std::sqrt(ex * ex + ey * ey) - ob.radius;
      const double dz = std::max(ob.p0.z() - p.z(), p.z() - ob.p1.z());
      if (dr <= 0.0 && dz <= 0.0) return std::max(dr, dz);
      const double a = std::max(dr, 0.0);
      const double b = std::max(dz, 0.0);
      return std::sqrt(a * a + b * b);
    }
    case ObstacleKind::kSphere:
      return (p - ob.p0).norm() - ob.radius;
    case ObstacleKind::kBox: {
      const Vec3 q = (ob.p0 - p).cwiseMax(p - ob.p1);
      const double outside = q.cwiseMax(0.0).norm();
      const double inside = std::min(q.maxCoeff(), 0.0);
      return outside + inside;
    }
  }
  return kInf;
}

}  // namespace irbl::models
