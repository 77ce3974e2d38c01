#pragma once
// Constant-velocity Kalman filter per neighbour track (the paper's relative localisation "fusing
// observations using a Kalman filter", sec. VI), with gating, greedy nearest-neighbour
// association, track birth / confirmation / deletion, at most cap::kMaxNeighbours tracks.
// Full: a new detection evicts the track farthest from the sensor (predicted position) when it is
// nearer than that track; otherwise it is refused. Either way the range of the robot left without
// a track is kept (unseen_range()), so the cell can stay clear of where it may be.
//
// Model per axis: x = [p, v], p' = p + v dt, v' = v, white-noise acceleration of spectral density
// q = accel_noise^2: Q = q [dt^3/3, dt^2/2; dt^2/2, dt]; measurement z = p + n, n ~ N(0, meas_sigma^2).
// With isotropic Q and R the three axes share one 2x2 covariance, so a track stores one P.
// Gating: chi-square on the 3-D innovation, d^2 = |z - p|^2 / (P_pp + R) <= gate_chi2 and
// |z - p| <= gate_max_dist. Association: pairs sorted by d^2, taken greedily (each track and each
// detection at most once). Unassociated detections start tentative tracks; a track is confirmed
// after confirm_hits updates (none is born within birth_exclusion of a live track); tentative tracks die after max_tentative_misses consecutive misses,
// any track when not updated for max_coast_s. A false positive thus needs confirm_hits
// consistent returns to reach the cell; a missed frame only makes a track coast.
// Blind coasting (off unless max_blind_coast_s > max_coast_s): a confirmed track partly out of the
// sensor's vertical window (SensorCoverage::out_of_window; a MID-360 sees -7..52 deg, so a robot
// 1 m below is hidden within ~8 m) is not evidence of absence: it holds its last position
// (velocity zeroed: the last detections saw only the part of the marker inside the window, biased
// toward it) up to max_blind_coast_s, or up to max_blind_keep_s while it is within
// blind_keep_radius of us horizontally, with the covariance growing as usual (the cell widens its
// CWVD margin with sigma). A held track that comes back into the window undetected is dropped by
// the max_coast_s rule. Seen in Table 4: a robot's track of one below it drifted off at 0.6 m/s,
// died after 1 s, and it descended onto it.
#include <Eigen/Geometry>
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/estimation/marker_detector.hpp"
#include "irbl/geometry/types.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::estimation {

struct TrackerConfig {
  double accel_noise = 1.5;       ///< m/s^2 (sqrt of the white-noise acceleration density)
  double meas_sigma = 0.10;       ///< m, per-axis detection noise
  double init_vel_sigma = 2.0;    ///< m/s, velocity prior of a new track
  double gate_chi2 = 16.27;       ///< chi-square 3 dof, 99.9 %
  double gate_max_dist = 2.0;     ///< m
  std::uint32_t confirm_hits = 3;
  std::uint32_t max_tentative_misses = 2;
  double max_coast_s = 1.0;       ///< s without an update before a track is dropped
  /// Same, while the track is outside the sensor's window; <= max_coast_s turns blind coasting
  /// off (the tracker's own default; pipeline::default_tracker() turns it on for flight, see
  /// docs/design-choices.md, "Neighbour blind cone").
  double max_blind_coast_s = 1.0;
  /// While blind, a track keeps its horizontal velocity (true) or holds still (false). The last
  /// views at the window's vertical edge bias the height, hence the vertical velocity, which is
  /// zeroed either way; a neighbour that flies on below keeps moving in the track.
  bool blind_coast_horizontal_velocity = false;
  /// A blind track within this horizontal distance of the sensor is kept past max_blind_coast_s
  /// while it stays that near, up to max_blind_keep_s: a robot lost under (over) us that has not
  /// come back into view is still there if it was slow, and one that moved away saw us go by
  /// (docs/design-choices.md "Neighbour blind cone"). 0: off.
  double blind_keep_radius = 0.0;  ///< m
  double max_blind_keep_s = 30.0;
  /// No track is born closer than this to an existing track (a second patch of a marker that is
  /// already tracked); robots closer than this would be in collision.
  double birth_exclusion = 0.5;   ///< m
};

/// Which side of the sensor's vertical window a held (blind-coasting) track is on.
enum class HiddenSide : std::int8_t { kBelow = -1, kNone = 0, kAbove = 1 };

/// What the sensor can see this frame, for the blind-coasting test: its origin and orientation
/// (sensor to world) and its vertical window in the sensor frame. A default-made coverage sees
/// everything (no blind region).
struct SensorCoverage {
  Vec3 origin = Vec3::Zero();
  Eigen::Quaterniond q_ws = Eigen::Quaterniond::Identity();
  double elevation_min_rad = -1e9;
  double elevation_max_rad = 1e9;
  /// True when a sphere (centre c, radius r, world frame) lies wholly above or below the window.
  [[nodiscard]] bool hides(const Vec3& c, double r) const;
  /// The blind-coasting test: kBelow (kAbove) when the sphere's centre is below (above) the
  /// window's bottom (top) edge moved in by half the sphere's angular radius, so that a part of it
  /// is out of view. The returns left are the part inside, so a track lost there sits too close to
  /// the window: its robot may be lower (higher) than the track says. Includes every hidden sphere.
  [[nodiscard]] HiddenSide out_of_window(const Vec3& c, double r) const;
};

struct NeighbourTrack {
  std::uint32_t id = 0;
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  double P_pp = 0.0, P_pv = 0.0, P_vv = 0.0;  ///< per-axis covariance (shared by x, y, z)
  double t = 0.0;              ///< time of the state (s)
  double last_update = 0.0;    ///< time of the last associated detection (s)
  std::uint32_t hits = 0;
  std::uint32_t misses = 0;    ///< consecutive updates without a detection
  bool confirmed = false;
  HiddenSide hidden = HiddenSide::kNone;  ///< held by blind coasting: where it went out of the window
};

struct NeighbourEstimate {
  std::uint32_t id = 0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double position_sigma = 0.0;  ///< per-axis 1-sigma
  /// Held by blind coasting outside our window: the robot may be anywhere under (over) us at
  /// about that height (the pipeline's level face, docs/design-choices.md "Neighbour blind cone").
  HiddenSide hidden = HiddenSide::kNone;
  double unseen_s = 0.0;  ///< time since the last detection (s)
};

using NeighbourEstimates = StaticVector<NeighbourEstimate, cap::kMaxNeighbours>;

enum class TrackerStatus : std::uint8_t {
  kOk = 0,
  kBadInput,       ///< non-finite time, time going back, or non-finite detection (skipped)
  kOverCapacity,   ///< kMaxNeighbours tracks alive: the farthest evicted or the new one refused
};

constexpr const char* to_string(TrackerStatus s) {
  switch (s) {
    case TrackerStatus::kOk: return "ok";
    case TrackerStatus::kBadInput: return "bad_input";
    case TrackerStatus::kOverCapacity: return "over_capacity";
  }
  return "unknown";
}

class NeighbourTracker {
 public:
  static constexpr double kNoUnseen = 1e300;
  explicit NeighbourTracker(const TrackerConfig& cfg = {}) : cfg_(cfg) {}
  [[nodiscard]] const TrackerConfig& config() const { return cfg_; }

  /// One frame of detections taken at time t_s (seconds, non-decreasing). Never allocates.
  [[nodiscard]] TrackerStatus update(double t_s, std::span<const MarkerDetection> detections,
                                      const SensorCoverage& coverage = {}, double neighbour_radius = 0.0);
  /// Confirmed tracks extrapolated (constant velocity) to t_s; the tracks are not changed.
  void estimates(double t_s, NeighbourEstimates* out) const;
  [[nodiscard]] std::span<const NeighbourTrack> tracks() const { return tracks_.span(); }
  /// Range from the sensor (coverage.origin) of the nearest robot the last update() left without a
  /// track (an evicted track, a refused detection, or one beyond cap::kMaxMarkerDetections);
  /// kNoUnseen (1e300) when none.
  [[nodiscard]] double unseen_range() const { return unseen_range_; }
  void reset() {
    tracks_.clear();
    last_t_ = -1e300;
    unseen_range_ = kNoUnseen;
  }

 private:
  void predict(NeighbourTrack& tr, double t) const;

  TrackerConfig cfg_;
  StaticVector<NeighbourTrack, cap::kMaxNeighbours> tracks_;
  std::uint32_t next_id_ = 1;
  double last_t_ = -1e300;
  double unseen_range_ = kNoUnseen;
  struct Pair {
    double d2;
    std::uint16_t track;
    std::uint16_t det;
  };
  StaticVector<Pair, cap::kMaxNeighbours * cap::kMaxMarkerDetections> pairs_;
};

}  // namespace irbl::estimation
