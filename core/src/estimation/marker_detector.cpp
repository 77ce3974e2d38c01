#include "irbl/estimation/marker_detector.hpp"

#include <algorithm>
#include <cmath>

namespace irbl::estimation {

std::uint32_t MarkerDetector::find(std::uint32_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

DetectorStatus MarkerDetector::detect(std::span<const ScanPoint> points, const Vec3& sensor_origin, MarkerDetections* out) {
  out->clear();
  rejected_wide_ = 0;
  if (!sensor_origin.allFinite() || !(cfg_.cluster_tolerance > 0.0) || !std::isfinite(cfg_.reflectivity_threshold))
    return DetectorStatus::kBadInput;
  DetectorStatus status = DetectorStatus::kOk;

  // 1. Bright returns.
  bright_.clear();
  const double min_r2 = cfg_.min_range * cfg_.min_range;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ScanPoint& s = points[i];
    if (!(s.reflectivity >= cfg_.reflectivity_threshold) || !s.p.allFinite()) continue;
    if ((s.p - sensor_origin).squaredNorm() < min_r2) continue;
    if (bright_.push_back(static_cast<std::uint32_t>(i)) != ContainerStatus::kOk) {
      status = DetectorStatus::kTooManyPoints;
      break;
    }
  }
  const std::size_t n = bright_.size();
  if (n == 0) return status;

  // 2. Single-linkage clustering: sort by x, then only pairs within tol in x can link.
  std::sort(bright_.begin(), bright_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return points[a].p.x() < points[b].p.x(); });
  for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  const double tol = cfg_.cluster_tolerance;
  const double tol2 = tol * tol;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& pi = points[bright_[i]].p;
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3& pj = points[bright_[j]].p;
      if (pj.x() - pi.x() > tol) break;
      if ((pj - pi).squaredNorm() <= tol2) {
        const std::uint32_t a = find(static_cast<std::uint32_t>(i));
        const std::uint32_t b = find(static_cast<std::uint32_t>(j));
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
      }
    }
  }

  // 3. Accumulate per cluster root.
  std::size_t clusters = 0;
  for (std::size_t i = 0; i < n; ++i) slot_[i] = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = find(static_cast<std::uint32_t>(i));
    if (slot_[r] < 0) {
      slot_[r] = static_cast<std::int32_t>(clusters);
      Acc& a = acc_[clusters++];
      a = Acc{};
      a.lo = a.hi = points[bright_[i]].p;
    }
    Acc& a = acc_[static_cast<std::size_t>(slot_[r])];
    const ScanPoint& s = points[bright_[i]];
    a.sum += s.p;
    a.lo = a.lo.cwiseMin(s.p);
    a.hi = a.hi.cwiseMax(s.p);
    a.t_sum += static_cast<double>(s.t_ns - points[bright_[0]].t_ns);
    ++a.n;
  }

  // 4. Corrected centre of every cluster (visible-surface bias removed).
  const std::int64_t t_ref = points[bright_[0]].t_ns;
  auto corrected = [&](const Vec3& centroid) {
    const Vec3 los = centroid - sensor_origin;
    const double r = los.norm();
    return r > 1e-9 ? Vec3(centroid + (cfg_.bias_gain * cfg_.marker_radius / r) * los) : centroid;
  };
  // 5. Merge patches of one marker (point-weighted), then filter and emit.
  const double merge2 = (cfg_.merge_gain * cfg_.marker_radius) * (cfg_.merge_gain * cfg_.marker_radius);
  for (std::size_t c = 0; c < clusters; ++c) {
    if (acc_[c].n == 0) continue;
    for (std::size_t e = c + 1; e < clusters; ++e) {
      if (acc_[e].n == 0) continue;
      const Vec3 pc = corrected(acc_[c].sum / static_cast<double>(acc_[c].n));
      const Vec3 pe = corrected(acc_[e].sum / static_cast<double>(acc_[e].n));
      if ((pc - pe).squaredNorm() > merge2) continue;
      acc_[c].sum += acc_[e].sum;
      acc_[c].lo = acc_[c].lo.cwiseMin(acc_[e].lo);
      acc_[c].hi = acc_[c].hi.cwiseMax(acc_[e].hi);
      acc_[c].t_sum += acc_[e].t_sum;
      acc_[c].n += acc_[e].n;
      acc_[e].n = 0;
      e = c;  // the merged centre moved: look at every other cluster again
    }
  }
  for (std::size_t c = 0; c < clusters; ++c) {
    const Acc& a = acc_[c];
    if (a.n == 0 || a.n < cfg_.min_points) continue;
    if ((a.hi - a.lo).norm() > cfg_.max_cluster_extent) {
      ++rejected_wide_;
      continue;
    }
    MarkerDetection d;
    d.points = a.n;
    d.centroid = a.sum / static_cast<double>(a.n);
    d.range = (d.centroid - sensor_origin).norm();
    d.position = corrected(d.centroid);
    d.t_ns = t_ref + static_cast<std::int64_t>(std::llround(a.t_sum / static_cast<double>(a.n)));
    if (out->push_back(d) != ContainerStatus::kOk) {
      // Full: keep the nearest ones (they matter most to the cell), replacing the farthest.
      status = DetectorStatus::kTooManyDetections;
      std::size_t far = 0;
      for (std::size_t k = 1; k < out->size(); ++k)
        if ((*out)[k].range > (*out)[far].range) far = k;
      if ((*out)[far].range > d.range) (*out)[far] = d;
    }
  }
  return status;
}

}  // namespace irbl::estimation
