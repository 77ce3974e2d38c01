#include "irbl/map/path_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace irbl::map {

PathProjection project_on_path(std::span<const Vec3> path, const Vec3& p) {
  PathProjection best;
  best.point = p;
  if (path.empty()) return best;
  best.point = path[0];
  best.distance = (p - path[0]).norm();
  double arc = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - path[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Vec3 q = path[i] + t * d;
    const double dist = (p - q).norm();
    const double len = std::sqrt(len2);
    if (dist < best.distance) {
      best = PathProjection{i, q, arc + t * len, dist};
    }
    arc += len;
  }
  return best;
}

double path_length(std::span<const Vec3> path) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) s += (path[i + 1] - path[i]).norm();
  return s;
}

double priced_length(const Vec3& a, const Vec3& b, double descent_factor, double ascent_factor) {
  const double dz = b.z() - a.z();
  return (b - a).norm() + (dz < 0.0 ? (descent_factor - 1.0) * -dz : (ascent_factor - 1.0) * dz);
}

double priced_path_length(std::span<const Vec3> path, double descent_factor, double ascent_factor) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) s += priced_length(path[i], path[i + 1], descent_factor, ascent_factor);
  return s;
}

Vec3 point_at_arc(std::span<const Vec3> path, double s, std::size_t* segment) {
  if (segment != nullptr) *segment = 0;
  if (path.empty()) return Vec3::Zero();
  if (!(s > 0.0)) return path[0];
  double arc = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    if (arc + len >= s && len > 0.0) {
      if (segment != nullptr) *segment = i;
      return path[i] + ((s - arc) / len) * (path[i + 1] - path[i]);
    }
    arc += len;
  }
  if (segment != nullptr) *segment = path.size() >= 2 ? path.size() - 2 : 0;
  return path.back();
}

}  // namespace irbl::map
