#include "irbl/estimation/marker_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace irbl::estimation {

std::uint32_t MarkerDetector::find(std::uint32_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

namespace {
bool is_bright(const ScanPoint& s, double threshold, const Vec3& origin, double min_r2) {
  return s.reflectivity >= threshold && s.p.allFinite() && (s.p - origin).squaredNorm() >= min_r2;
}
}  // namespace

// More bright returns than fit: keep the nearest. A range histogram gives the boundary bin; every
// return of the nearer bins is kept and the boundary bin fills the slots left (scan order), so all
// returns nearer than the boundary bin's lower edge are in.
void MarkerDetector::keep_nearest_bright(std::span<const ScanPoint> points, const Vec3& sensor_origin) {
  const double min_r2 = cfg_.min_range * cfg_.min_range;
  range_hist_.fill(0);
  const auto bin_of = [&](const ScanPoint& s) {
    const double b = (s.p - sensor_origin).norm() / kRangeBin;
    return b < static_cast<double>(kRangeBins - 1) ? static_cast<std::size_t>(b) : kRangeBins - 1;
  };
  for (const ScanPoint& s : points) {
    if (is_bright(s, cfg_.reflectivity_threshold, sensor_origin, min_r2)) ++range_hist_[bin_of(s)];
  }
  std::size_t boundary = 0;
  std::size_t below = 0;  // returns in the bins before `boundary`
  while (boundary + 1 < kRangeBins && below + range_hist_[boundary] <= cap::kMaxMarkerPoints) {
    below += range_hist_[boundary++];
  }
  kept_range_ = static_cast<double>(boundary) * kRangeBin;
  bright_.clear();
  std::size_t boundary_slots = cap::kMaxMarkerPoints - below;  // the nearer bins' returns always fit
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ScanPoint& s = points[i];
    if (!is_bright(s, cfg_.reflectivity_threshold, sensor_origin, min_r2)) continue;
    const std::size_t b = bin_of(s);
    if (b == boundary && boundary_slots > 0) {
      --boundary_slots;
    } else if (b >= boundary) {
      continue;
    }
    (void)bright_.push_back(static_cast<std::uint32_t>(i));
  }
}

// Splits the returns in members_ (cluster `c`, too wide for one marker) into parts no wider than
// split_extent by recursive 2-means, seeded at the extremes of the widest bounding-box axis. The
// first part replaces acc_[c], the others are appended from acc_[clusters]. When that takes more
// than kMaxSplitParts parts the cluster stays whole (no robot: rejected as wide if it is). Returns
// the new cluster count.
std::size_t MarkerDetector::split_wide(std::span<const ScanPoint> points, std::size_t c, std::size_t clusters) {
  const std::int64_t t_ref = points[bright_[0]].t_ns;
  const auto pt = [&](std::uint32_t m) -> const Vec3& { return points[bright_[m]].p; };
  const auto fill = [&](std::size_t b, std::size_t e, Acc& a) {
    a = Acc{};
    a.lo = a.hi = pt(members_[b]);
    for (std::size_t k = b; k < e; ++k) {
      const Vec3& q = pt(members_[k]);
      a.sum += q;
      a.lo = a.lo.cwiseMin(q);
      a.hi = a.hi.cwiseMax(q);
      a.t_sum += static_cast<double>(points[bright_[members_[k]]].t_ns - t_ref);
      ++a.n;
    }
  };
  struct Range {
    std::uint32_t b, e;
  };
  std::array<Range, 2 * kMaxSplitParts> stack{};
  std::size_t top = 0;
  stack[top++] = {0, static_cast<std::uint32_t>(members_.size())};
  std::size_t parts = 0;
  std::array<Range, kMaxSplitParts> done{};
  while (top > 0) {
    const Range r = stack[--top];
    Acc a;
    fill(r.b, r.e, a);
    const Vec3 ext = a.hi - a.lo;
    if (ext.norm() > cfg_.split_extent && r.e - r.b >= 2) {
      if (parts + top + 2 > kMaxSplitParts) return clusters;  // too large for marker-sized parts: whole
      Eigen::Index axis = 0;
      (void)ext.maxCoeff(&axis);
      Vec3 c0 = pt(members_[r.b]);
      Vec3 c1 = c0;
      for (std::size_t k = r.b; k < r.e; ++k) {
        const Vec3& q = pt(members_[k]);
        if (q[axis] < c0[axis]) c0 = q;
        if (q[axis] > c1[axis]) c1 = q;
      }
      for (int it = 0; it < 8; ++it) {  // Lloyd iterations
        Vec3 s0 = Vec3::Zero(), s1 = Vec3::Zero();
        double n0 = 0.0, n1 = 0.0;
        for (std::size_t k = r.b; k < r.e; ++k) {
          const Vec3& q = pt(members_[k]);
          if ((q - c0).squaredNorm() <= (q - c1).squaredNorm()) {
            s0 += q;
            n0 += 1.0;
          } else {
            s1 += q;
            n1 += 1.0;
          }
        }
        if (n0 == 0.0 || n1 == 0.0) break;
        c0 = s0 / n0;
        c1 = s1 / n1;
      }
      const auto mid = std::partition(members_.begin() + r.b, members_.begin() + r.e, [&](std::uint32_t m) {
        return (pt(m) - c0).squaredNorm() <= (pt(m) - c1).squaredNorm();
      });
      const auto m = static_cast<std::uint32_t>(mid - members_.begin());
      if (m > r.b && m < r.e) {
        stack[top++] = {r.b, m};
        stack[top++] = {m, r.e};
        continue;
      }
    }
    done[parts++] = r;
  }
  for (std::size_t k = 0; k < parts; ++k) fill(done[k].b, done[k].e, k == 0 ? acc_[c] : acc_[clusters++]);
  ++split_clusters_;
  return clusters;
}

DetectorStatus MarkerDetector::detect(std::span<const ScanPoint> points, const Vec3& sensor_origin, MarkerDetections* out) {
  out->clear();
  rejected_wide_ = 0;
  split_clusters_ = 0;
  kept_range_ = std::numeric_limits<double>::infinity();
  dropped_range_ = std::numeric_limits<double>::infinity();
  points_overflowed_ = false;
  detections_overflowed_ = false;
  if (!sensor_origin.allFinite() || !(cfg_.cluster_tolerance > 0.0) || !std::isfinite(cfg_.reflectivity_threshold))
    return DetectorStatus::kBadInput;
  DetectorStatus status = DetectorStatus::kOk;

  // 1. Bright returns.
  bright_.clear();
  const double min_r2 = cfg_.min_range * cfg_.min_range;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!is_bright(points[i], cfg_.reflectivity_threshold, sensor_origin, min_r2)) continue;
    if (bright_.push_back(static_cast<std::uint32_t>(i)) != ContainerStatus::kOk) {
      status = DetectorStatus::kTooManyPoints;
      points_overflowed_ = true;
      keep_nearest_bright(points, sensor_origin);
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

  // 3b. A cluster too wide for one marker is split (robots flying close together chain into one
  // single-linkage cluster): its returns are divided by 2-means until every part fits.
  const std::size_t raw_clusters = clusters;
  for (std::size_t c = 0; c < raw_clusters; ++c) {
    if (!(cfg_.split_extent > 0.0) || (acc_[c].hi - acc_[c].lo).norm() <= cfg_.split_extent) continue;
    members_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (slot_[find(static_cast<std::uint32_t>(i))] == static_cast<std::int32_t>(c)) (void)members_.push_back(static_cast<std::uint32_t>(i));
    }
    clusters = split_wide(points, c, clusters);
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
      if (status == DetectorStatus::kOk) status = DetectorStatus::kTooManyDetections;
      detections_overflowed_ = true;
      std::size_t far = 0;
      for (std::size_t k = 1; k < out->size(); ++k)
        if ((*out)[k].range > (*out)[far].range) far = k;
      if ((*out)[far].range > d.range) {
        dropped_range_ = std::min(dropped_range_, (*out)[far].range);
        (*out)[far] = d;
      } else {
        dropped_range_ = std::min(dropped_range_, d.range);
      }
    }
  }
  return status;
}

}  // namespace irbl::estimation
