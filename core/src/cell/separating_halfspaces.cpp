#include "irbl/cell/separating_halfspaces.hpp"

#include <cmath>
#include <limits>

namespace irbl::cell {

SeparationStatus SeparatingHalfSpaces::build(const Vec3& p, std::span<const Vec3> points, double delta, double r_s,
                                             geom::Polytope& out, std::uint32_t& faces_added) {
  faces_added = 0;
  alive_.clear();
  if (!p.allFinite() || !(delta > 0.0) || !std::isfinite(delta) || !std::isfinite(r_s) ||
      points.size() > cap::kMaxObstaclePoints) {
    return SeparationStatus::kInvalidInput;
  }
  const double reach2 = (r_s + delta) * (r_s + delta);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) return SeparationStatus::kInvalidInput;
    const double d2 = (points[i] - p).squaredNorm();
    if (d2 <= delta * delta) return SeparationStatus::kSeedInObstacle;
    if (d2 < reach2) (void)alive_.push_back(static_cast<std::uint32_t>(i));
  }
  while (!alive_.empty()) {
    // Nearest remaining point.
    std::size_t best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < alive_.size(); ++k) {
      const double d2 = (points[alive_[k]] - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = k;
      }
    }
    const Vec3 o = points[alive_[best]];
    geom::HalfSpace h;
    h.n = (o - p) / std::sqrt(best_d2);
    h.d = h.n.dot(o) - delta;
    if (out.add(h) != ContainerStatus::kOk) return SeparationStatus::kFaceCapacity;
    ++faces_added;
    // Drop every point this plane separates (o included), keeping the others.
    const double no = h.n.dot(o);
    std::size_t keep = 0;
    for (std::size_t k = 0; k < alive_.size(); ++k) {
      if (h.n.dot(points[alive_[k]]) < no) alive_[keep++] = alive_[k];
    }
    alive_.truncate(keep);
  }
  return SeparationStatus::kOk;
}

}  // namespace irbl::cell
