#include "irbl/cell/cell_samples.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace irbl::cell {

namespace {

// Faces in grid-local form: n.(c + (x, y, z)) <= d  <=>  n_x x <= rhs0 - n_y y - n_z z.
struct LocalFace {
  double nx, ny, nz, rhs0;
};

// Inward margin so stored samples satisfy every constraint strictly (robust to rounding).
constexpr double kMargin = 1e-9;

}  // namespace

std::size_t CellSamples::scan(const CellRegion& region, double h, bool emit) {
  std::array<LocalFace, kMaxCellFaces> faces{};
  const std::size_t nf = region.faces.size();
  for (std::size_t f = 0; f < nf; ++f) {
    const geom::HalfSpace& hs = region.faces[f];
    faces[f] = {hs.n.x(), hs.n.y(), hs.n.z(), hs.d - hs.n.dot(region.center) - kMargin};
  }
  const double r = region.radius;
  const long kmax = static_cast<long>(std::floor(r / h));
  const long kz = region.planar ? 0 : kmax;
  const double r2 = r * r;
  const double cx = region.center.x();
  const double cy = region.center.y();
  const double cz = region.center.z();
  std::size_t count = 0;
  for (long k = -kz; k <= kz; ++k) {
    const double z = static_cast<double>(k) * h;
    for (long j = -kmax; j <= kmax; ++j) {
      const double y = static_cast<double>(j) * h;
      const double rest = r2 - y * y - z * z;
      if (rest < 0.0) continue;
      const double half = std::sqrt(rest) - kMargin;
      double lo = -half;
      double hi = half;
      for (std::size_t f = 0; f < nf && lo <= hi; ++f) {
        const LocalFace& lf = faces[f];
        const double rhs = lf.rhs0 - lf.ny * y - lf.nz * z;
        if (lf.nx > 1e-12) {
          hi = std::min(hi, rhs / lf.nx);
        } else if (lf.nx < -1e-12) {
          lo = std::max(lo, rhs / lf.nx);
        } else if (rhs < 0.0) {
          hi = lo - 1.0;  // the row misses this face's half-space entirely
        }
      }
      if (lo > hi) continue;
      const double ilo = std::ceil(lo / h);
      const double ihi = std::floor(hi / h);
      if (ilo > ihi) continue;
      const std::size_t n = static_cast<std::size_t>(ihi - ilo) + 1U;
      if (emit) {
        const double py = cy + y;
        const double pz = cz + z;
        for (double i = ilo; i <= ihi; i += 1.0) {
          if (points_.emplace_back(cx + i * h, py, pz) != ContainerStatus::kOk) return count;
          ++count;
        }
      } else {
        count += n;
      }
    }
  }
  return count;
}

SampleStatus CellSamples::build(const CellRegion& region, double h_requested, std::size_t min_samples) {
  points_.clear();
  spacing_ = h_requested;
  if (!region.center.allFinite() || !std::isfinite(region.radius) || !(region.radius > 0.0) ||
      !std::isfinite(h_requested) || !(h_requested > 0.0)) {
    return SampleStatus::kInvalidInput;
  }
  for (const geom::HalfSpace& f : region.faces) {
    if (!f.n.allFinite() || !std::isfinite(f.d)) return SampleStatus::kInvalidInput;
  }
  const double dim = region.planar ? 2.0 : 3.0;
  // Never more grid rows than this (bounds the scan cost for absurdly small h).
  double h = std::max(h_requested, region.radius / 400.0);
  std::size_t count = scan(region, h, false);
  for (int it = 0; it < 12 && count > kCapacity; ++it) {
    // Sample count scales like h^-dim; aim 2 % under the capacity.
    h *= std::pow(static_cast<double>(count) / (0.98 * static_cast<double>(kCapacity)), 1.0 / dim);
    count = scan(region, h, false);
  }
  while (count > kCapacity) {  // pathological: keep doubling until it fits
    h *= 2.0;
    count = scan(region, h, false);
  }
  for (int it = 0; it < 3 && count < min_samples && h > region.radius / 400.0; ++it) {
    const double finer = 0.5 * h;
    const std::size_t finer_count = scan(region, finer, false);
    if (finer_count > kCapacity) break;
    h = finer;
    count = finer_count;
  }
  spacing_ = h;
  if (count == 0) return SampleStatus::kEmpty;
  (void)scan(region, h, true);
  return SampleStatus::kOk;
}

}  // namespace irbl::cell
