#include "irbl/cell/cell_samples.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace irbl::cell {

namespace {

// A face relative to the region centre c, solved for x along a grid row:
// n.(c + (x, y, z)) <= d  <=>  n_x x <= rhs0 - n_y y - n_z z.
struct LocalFace {
  double inv_nx, ny, nz, rhs0;
};

// Inward margin so stored samples satisfy every constraint strictly (robust to rounding).
constexpr double kMargin = 1e-9;

}  // namespace

std::size_t CellSamples::scan(const CellRegion& region, double h, bool emit) {
  // Faces sorted by the sign of n.x: each bounds a row from above (n.x > 0), from below (n.x < 0)
  // or cuts it entirely (n.x ~ 0). Multiplying by 1/n.x instead of dividing: the rows' bounds are
  // the scan's inner loop, run for every grid row of every coarsening pass.
  std::array<LocalFace, kMaxCellFaces> upper{};
  std::array<LocalFace, kMaxCellFaces> lower{};
  std::array<LocalFace, kMaxCellFaces> level{};
  std::size_t nu = 0, nl = 0, nz0 = 0;
  for (const geom::HalfSpace& hs : region.faces) {
    const double nx = hs.n.x();
    const double rhs0 = hs.d - hs.n.dot(region.center) - kMargin;
    if (nx > 1e-12) {
      upper[nu++] = {1.0 / nx, hs.n.y(), hs.n.z(), rhs0};
    } else if (nx < -1e-12) {
      lower[nl++] = {1.0 / nx, hs.n.y(), hs.n.z(), rhs0};
    } else {
      level[nz0++] = {0.0, hs.n.y(), hs.n.z(), rhs0};
    }
  }
  const double r = region.radius;
  const long kmax = static_cast<long>(std::floor(r / h));
  const long kz = region.planar ? 0 : kmax;
  const double r2 = r * r;
  if (!emit) {
    // Counting only (the coarsening passes): rows in y-major order, so that each face's
    // rhs0 - n_y y is formed once per y instead of once per row. The same operations in the same
    // order as the emitting loop below ((rhs0 - n_y y) - n_z z), so the same rows and counts.
    std::array<double, kMaxCellFaces> au{}, al{}, a0{};
    std::size_t total = 0;
    for (long j = -kmax; j <= kmax; ++j) {
      const double y = static_cast<double>(j) * h;
      const double ry = r2 - y * y;
      for (std::size_t f = 0; f < nu; ++f) au[f] = upper[f].rhs0 - upper[f].ny * y;
      for (std::size_t f = 0; f < nl; ++f) al[f] = lower[f].rhs0 - lower[f].ny * y;
      for (std::size_t f = 0; f < nz0; ++f) a0[f] = level[f].rhs0 - level[f].ny * y;
      for (long k = -kz; k <= kz; ++k) {
        const double z = static_cast<double>(k) * h;
        const double rest = ry - z * z;
        if (rest < 0.0) continue;
        const double half = std::sqrt(rest) - kMargin;
        double lo = -half;
        double hi = half;
        bool cut = false;
        for (std::size_t f = 0; f < nz0; ++f) cut = cut || a0[f] - level[f].nz * z < 0.0;
        if (cut) continue;
        for (std::size_t f = 0; f < nu; ++f) hi = std::min(hi, (au[f] - upper[f].nz * z) * upper[f].inv_nx);
        for (std::size_t f = 0; f < nl; ++f) lo = std::max(lo, (al[f] - lower[f].nz * z) * lower[f].inv_nx);
        if (lo > hi) continue;
        const double ilo = std::ceil(lo / h);
        const double ihi = std::floor(hi / h);
        if (ilo > ihi) continue;
        total += static_cast<std::size_t>(ihi - ilo) + 1U;
      }
    }
    return total;
  }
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
      bool cut = false;  // the row misses a level face's half-space entirely
      for (std::size_t f = 0; f < nz0; ++f) cut = cut || level[f].rhs0 - level[f].ny * y - level[f].nz * z < 0.0;
      if (cut) continue;
      for (std::size_t f = 0; f < nu; ++f) {
        hi = std::min(hi, (upper[f].rhs0 - upper[f].ny * y - upper[f].nz * z) * upper[f].inv_nx);
      }
      for (std::size_t f = 0; f < nl; ++f) {
        lo = std::max(lo, (lower[f].rhs0 - lower[f].ny * y - lower[f].nz * z) * lower[f].inv_nx);
      }
      if (lo > hi) continue;
      const double ilo = std::ceil(lo / h);
      const double ihi = std::floor(hi / h);
      if (ilo > ihi) continue;
      const double py = cy + y;
      const double pz = cz + z;
      for (double i = ilo; i <= ihi; i += 1.0) {
        if (points_.emplace_back(cx + i * h, py, pz) != ContainerStatus::kOk) return count;
        ++count;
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
