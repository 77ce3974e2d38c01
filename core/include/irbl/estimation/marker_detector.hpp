#pragma once
// Neighbour detection from retro-reflective marker returns (the paper's relative localisation,
// sec. VI: robots carry reflective markers, the LiDAR sees them as high-reflectivity returns).
//
// 1. keep returns with reflectivity >= threshold (at most cap::kMaxMarkerPoints: when more arrive,
//    the nearest by range are kept through a range histogram, and kept_range() says how far every
//    bright return was kept; the farther ones are not detected, so the map takes them as obstacles);
// 2. Euclidean clustering (single linkage, distance <= cluster_tolerance) with union-find over a
//    sweep in x: O(n log n + n w) time, fixed memory;
// 3. one detection per cluster with min_points <= size and extent <= max_cluster_extent. A cluster
//    wider than one marker's returns can be (split_extent) is first split by recursive 2-means into
//    parts no wider than that, at most kMaxSplitParts: robots flying close together chain into one
//    single-linkage cluster, and each must keep its own detection and track. A reflector that
//    splits into marker-sized parts is taken as that many robots (their CWVD faces keep the cell
//    farther from it than an obstacle would); one too large to split is no robot and is rejected;
// 4. bias correction: a LiDAR only sees the half of the marker sphere facing it, so the mean of
//    the returns lies in front of the centre. For a sphere of radius r sampled uniformly in angle
//    from afar (the returns are then uniform over the projected disc), a return at disc radius rho
//    lies sqrt(r^2 - rho^2) in front of the centre, whose mean over the disc is 2r/3. The centroid
//    is therefore moved 2r/3 (bias_gain * marker_radius) away from the sensor along the line of
//    sight. Exact in expectation for any number of returns, so it also holds for 1-point clusters.
// 5. at range the returns on one marker are sparse and may form several clusters: clusters whose
//    corrected centres are within merge_gain * marker_radius are merged (point-weighted).
#include <algorithm>
#include <array>
#include <cstdint>
#include <numbers>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/estimation/scan_point.hpp"
#include "irbl/geometry/types.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::estimation {

struct MarkerDetectorConfig {
  double reflectivity_threshold = 150.0;  ///< Livox: > 150 is retro-reflective
  double cluster_tolerance = 0.35;        ///< m, single-linkage distance
  std::uint32_t min_points = 1;           ///< smallest cluster reported
  double max_cluster_extent = 1.5;        ///< m, bounding-box diagonal of a robot's returns
  /// m, widest returns of one marker sphere (marker_sphere_extent(r) + noise; size_for_marker sets
  /// it): a wider cluster is split (step 3). <= 0 turns splitting off.
  double split_extent = 0.89;
  double min_range = 0.3;                 ///< m, returns closer than this are the robot itself
  double marker_radius = 0.2;             ///< m, radius of the marker sphere (bias correction)
  double bias_gain = 2.0 / 3.0;           ///< correction = bias_gain * marker_radius (see above)
  /// Clusters whose corrected centres are closer than merge_gain * marker_radius (2r: the patches can sit on
  /// opposite rims of the visible disc) are one marker
  /// seen as separate patches (sparse returns at range); two robot markers that close would touch.
  double merge_gain = 2.0;
};

/// The largest axis-aligned bounding-box diagonal of returns from any part of a sphere of radius
/// r: each axis spans at most 2r, so 2 sqrt(3) r (the visible cap from close up along an axis spans
/// 3 r, along a diagonal 3.13 r). A robot's cluster is never wider than this plus the range noise.
constexpr double marker_sphere_extent(double r) { return 2.0 * std::numbers::sqrt3 * r; }

/// Sizes a detector for markers of radius r: bias correction, and the extent filter raised to
/// cover every view of the sphere (2r + 0.5, used before, rejected a 1 m marker seen from 2.6 m:
/// that neighbour went untracked and its returns into the map as an obstacle).
inline void size_for_marker(MarkerDetectorConfig& cfg, double r, double noise_allowance = 0.2) {
  cfg.marker_radius = r;
  cfg.max_cluster_extent = std::max(cfg.max_cluster_extent, marker_sphere_extent(r) + noise_allowance);
  cfg.split_extent = marker_sphere_extent(r) + noise_allowance;
}

struct MarkerDetection {
  Vec3 position = Vec3::Zero();   ///< corrected centre estimate
  Vec3 centroid = Vec3::Zero();   ///< raw mean of the returns
  std::uint32_t points = 0;
  double range = 0.0;             ///< sensor to centroid
  std::int64_t t_ns = 0;          ///< mean capture time of the returns
};

using MarkerDetections = StaticVector<MarkerDetection, cap::kMaxMarkerDetections>;

enum class DetectorStatus : std::uint8_t {
  kOk = 0,
  kBadInput,             ///< non-finite sensor origin or config
  kTooManyPoints,        ///< more bright returns than kMaxMarkerPoints (the nearest kept)
  kTooManyDetections,    ///< more clusters than kMaxMarkerDetections (nearest kept)
};

constexpr const char* to_string(DetectorStatus s) {
  switch (s) {
    case DetectorStatus::kOk: return "ok";
    case DetectorStatus::kBadInput: return "bad_input";
    case DetectorStatus::kTooManyPoints: return "too_many_points";
    case DetectorStatus::kTooManyDetections: return "too_many_detections";
  }
  return "unknown";
}

class MarkerDetector {
 public:
  explicit MarkerDetector(const MarkerDetectorConfig& cfg = {}) : cfg_(cfg) {}
  [[nodiscard]] const MarkerDetectorConfig& config() const { return cfg_; }

  /// Detections in the frame of `points` (sensor_origin in the same frame). Non-finite points are
  /// skipped. Never allocates.
  [[nodiscard]] DetectorStatus detect(std::span<const ScanPoint> points, const Vec3& sensor_origin, MarkerDetections* out);
  /// Bright clusters of the last detect() dropped as too wide for a marker (counted, not silent:
  /// a robot's cluster landing here means max_cluster_extent is too small for its marker).
  [[nodiscard]] std::uint32_t rejected_wide() const { return rejected_wide_; }
  /// Clusters of the last detect() too wide for one marker and split into parts.
  [[nodiscard]] std::uint32_t split_clusters() const { return split_clusters_; }
  /// Most parts one wide cluster is split into.
  static constexpr std::size_t kMaxSplitParts = 16;
  /// Every bright return of the last detect() nearer than this (m) was clustered; +inf when all
  /// were (no overflow of cap::kMaxMarkerPoints).
  [[nodiscard]] double kept_range() const { return kept_range_; }
  /// Range of the nearest cluster the last detect() dropped for cap::kMaxMarkerDetections; +inf
  /// when none.
  [[nodiscard]] double dropped_range() const { return dropped_range_; }
  /// The last detect() kept only the nearest bright returns / the nearest clusters.
  [[nodiscard]] bool points_overflowed() const { return points_overflowed_; }
  [[nodiscard]] bool detections_overflowed() const { return detections_overflowed_; }

  /// Range bins of the overflow selection: kRangeBin wide, the last one open-ended.
  static constexpr std::size_t kRangeBins = 1024;
  static constexpr double kRangeBin = 0.1;  ///< m

 private:
  std::uint32_t find(std::uint32_t i);
  void keep_nearest_bright(std::span<const ScanPoint> points, const Vec3& sensor_origin);
  std::size_t split_wide(std::span<const ScanPoint> points, std::size_t c, std::size_t clusters);

  MarkerDetectorConfig cfg_;
  std::uint32_t rejected_wide_ = 0;
  std::uint32_t split_clusters_ = 0;
  double kept_range_ = 0.0;
  double dropped_range_ = 0.0;
  bool points_overflowed_ = false;
  bool detections_overflowed_ = false;
  std::array<std::uint32_t, kRangeBins> range_hist_{};
  // Work arrays sized at compile time (members: make the detector once at init).
  StaticVector<std::uint32_t, cap::kMaxMarkerPoints> bright_;  // indices into points
  StaticVector<std::uint32_t, cap::kMaxMarkerPoints> members_;  // indices into bright_ (split_wide)
  std::uint32_t parent_[cap::kMaxMarkerPoints] = {};
  std::int32_t slot_[cap::kMaxMarkerPoints] = {};
  struct Acc {
    Vec3 sum = Vec3::Zero();
    Vec3 lo = Vec3::Zero();
    Vec3 hi = Vec3::Zero();
    double t_sum = 0.0;
    std::uint32_t n = 0;
  };
  Acc acc_[cap::kMaxMarkerPoints];
};

}  // namespace irbl::estimation
