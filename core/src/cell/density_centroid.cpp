#include "irbl/cell/density_centroid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace irbl::cell {

// The hot loops read the samples as packed xyz doubles (Eigen's Vector3d has no padding): one pass
// per beta trial, cheap even unoptimised.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

void SampleDistances::compute(std::span<const Vec3> samples, const Vec3& target) {
  r_.clear();
  target_ = target;
  const std::size_t n = std::min(samples.size(), r_.capacity());
  const double* q = samples.empty() ? nullptr : samples.data()->data();
  const double tx = target.x();
  const double ty = target.y();
  const double tz = target.z();
  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = q[3 * i] - tx;
    const double dy = q[3 * i + 1] - ty;
    const double dz = q[3 * i + 2] - tz;
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    (void)r_.push_back(r);
    r_min = std::min(r_min, r);
  }
  r_min_ = n > 0 ? r_min : 0.0;
}

Vec3 density_centroid(std::span<const Vec3> samples, const SampleDistances& dist, double beta) {
  const std::span<const double> rs = dist.values();
  const std::size_t n = std::min(samples.size(), rs.size());
  if (n == 0) return Vec3::Zero();
  const double* q = samples.data()->data();
  const double* r = rs.data();
  double sw = 0.0;
  double sx = 0.0;
  double sy = 0.0;
  double sz = 0.0;
  if (!(beta > 0.0) || !std::isfinite(beta)) {
    for (std::size_t i = 0; i < n; ++i) {
      sx += q[3 * i];
      sy += q[3 * i + 1];
      sz += q[3 * i + 2];
    }
    const double inv = 1.0 / static_cast<double>(n);
    return {sx * inv, sy * inv, sz * inv};
  }
  const double inv_beta = 1.0 / beta;
  const double r_min = dist.min();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = std::exp((r_min - r[i]) * inv_beta);  // eq. (4), scaled by exp(r_min/beta)
    sw += w;
    sx += w * q[3 * i];
    sy += w * q[3 * i + 1];
    sz += w * q[3 * i + 2];
  }
  // sw >= 1: the nearest sample has weight exactly 1.
  return {sx / sw, sy / sw, sz / sw};
}

}  // namespace irbl::cell
