#include "irbl/cell/density_centroid.hpp"

#include <algorithm>
#include <cmath>

namespace irbl::cell {

// The hot loops read the samples as packed xyz doubles (Eigen's Vector3d has no padding): one pass
// per beta trial, cheap even unoptimised.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

void SampleDistances::compute(std::span<const Vec3> samples, const Vec3& target) {
  target_ = target;
  size_ = std::min(samples.size(), r_.size());
  if (size_ == 0) {
    r_min_ = 0.0;
    return;
  }
  // One array expression, so that the square roots vectorise (a scalar loop calling std::sqrt
  // keeps errno's slow path); the same operations in the same order as dx*dx + dy*dy + dz*dz.
  const double* q = samples.data()->data();
  const auto n = static_cast<Eigen::Index>(size_);
  const Eigen::Map<const Eigen::ArrayXd, 0, Eigen::InnerStride<3>> qx(q, n);
  const Eigen::Map<const Eigen::ArrayXd, 0, Eigen::InnerStride<3>> qy(q + 1, n);
  const Eigen::Map<const Eigen::ArrayXd, 0, Eigen::InnerStride<3>> qz(q + 2, n);
  Eigen::Map<Eigen::ArrayXd> r(r_.data(), n);
  r = ((qx - target.x()).square() + (qy - target.y()).square() + (qz - target.z()).square()).sqrt();
  r_min_ = r.minCoeff();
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
  // Weights of eq. (4), scaled by exp(r_min/beta), a chunk at a time through Eigen's vectorised
  // exp; fixed-size buffer, no allocation.
  constexpr std::size_t kChunk = 256;
  Eigen::Array<double, kChunk, 1> w;
  for (std::size_t i0 = 0; i0 < n; i0 += kChunk) {
    const auto m = static_cast<Eigen::Index>(std::min(kChunk, n - i0));
    const Eigen::Map<const Eigen::ArrayXd> rc(r + i0, m);
    w.head(m) = ((r_min - rc) * inv_beta).exp();
    const Eigen::Map<const Eigen::ArrayXd, 0, Eigen::InnerStride<3>> qx(q + 3 * i0, m);
    const Eigen::Map<const Eigen::ArrayXd, 0, Eigen::InnerStride<3>> qy(q + 3 * i0 + 1, m);
    const Eigen::Map<const Eigen::ArrayXd, 0, Eigen::InnerStride<3>> qz(q + 3 * i0 + 2, m);
    sw += w.head(m).sum();
    sx += (w.head(m) * qx).sum();
    sy += (w.head(m) * qy).sum();
    sz += (w.head(m) * qz).sum();
  }
  // sw >= 1: the nearest sample has weight exactly 1.
  return {sx / sw, sy / sw, sz / sw};
}

}  // namespace irbl::cell
