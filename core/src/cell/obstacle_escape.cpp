#include "irbl/cell/obstacle_escape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace irbl::cell {

EscapeResult obstacle_escape(const Vec3& p, std::span<const Vec3> points, double radius, double clearance,
                             double max_step, bool planar, std::span<const geom::HalfSpace> keep_in) {
  EscapeResult out;
  out.target = p;
  const double big_r = radius + std::max(0.0, clearance);
  double nearest2 = std::numeric_limits<double>::infinity();
  Vec3 n = Vec3::Zero();
  for (const Vec3& o : points) {
    const Vec3 d = p - o;
    const double l2 = d.squaredNorm();
    nearest2 = std::min(nearest2, l2);
    if (l2 >= big_r * big_r || l2 < 1e-18) continue;
    const double l = std::sqrt(l2);
    n += d * ((big_r - l) / l);
  }
  out.clearance = std::sqrt(nearest2);
  if (planar) n.z() = 0.0;  // the way out stays in the cell's plane
  if (!(n.norm() > 1e-9)) return out;  // surrounded (or nothing to escape from)
  const Vec3 u = n.normalized();
  // Smallest s >= 0 with ||p + s u - o|| >= R for every point now inside R.
  double s = 0.0;
  for (const Vec3& o : points) {
    const Vec3 d = p - o;
    const double c = d.squaredNorm() - big_r * big_r;
    if (c >= 0.0) continue;
    const double b = u.dot(d);
    s = std::max(s, -b + std::sqrt(b * b - c));  // b^2 - c > 0 since c < 0
  }
  if (!(s <= max_step)) return out;
  const Vec3 e = p + s * u;
  for (const Vec3& o : points) {
    if ((e - o).squaredNorm() < radius * radius) return out;  // the way out runs into another point
  }
  for (const geom::HalfSpace& h : keep_in) {
    if (h.signed_distance(e) > std::max(0.0, h.signed_distance(p)) + 1e-9) return out;
  }
  out.found = true;
  out.target = e;
  return out;
}

}  // namespace irbl::cell
