#include "irbl/cell/density_centroid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace irbl::cell {

void SampleDistances::compute(std::span<const Vec3> samples, const Vec3& target) {
  r_.clear();
  target_ = target;
  double r_min = std::numeric_limits<double>::infinity();
  const std::size_t n = std::min(samples.size(), r_.capacity());
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (samples[i] - target).norm();
    (void)r_.push_back(r);
    r_min = std::min(r_min, r);
  }
  r_min_ = n > 0 ? r_min : 0.0;
}

Vec3 density_centroid(std::span<const Vec3> samples, const SampleDistances& dist, double beta) {
  const std::span<const double> r = dist.values();
  const std::size_t n = std::min(samples.size(), r.size());
  if (n == 0) return Vec3::Zero();
  double sw = 0.0;
  double sx = 0.0;
  double sy = 0.0;
  double sz = 0.0;
  if (!(beta > 0.0) || !std::isfinite(beta)) {
    for (std::size_t i = 0; i < n; ++i) {
      sx += samples[i].x();
      sy += samples[i].y();
      sz += samples[i].z();
    }
    const double inv = 1.0 / static_cast<double>(n);
    return {sx * inv, sy * inv, sz * inv};
  }
  const double inv_beta = 1.0 / beta;
  const double r_min = dist.min();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = std::exp((r_min - r[i]) * inv_beta);  // eq. (4), scaled by exp(r_min/beta)
    sw += w;
    sx += w * samples[i].x();
    sy += w * samples[i].y();
    sz += w * samples[i].z();
  }
  // sw >= 1: the nearest sample has weight exactly 1.
  return {sx / sw, sy / sw, sz / sw};
}

}  // namespace irbl::cell
