#pragma once
// LiDAR simulator with the Livox MID-360's geometry: 360 deg horizontal x -7..52 deg vertical,
// non-repetitive scan, 10 Hz frames, range noise, ~40 m range, returns carrying reflectivity.
//
// Scan pattern (choice, documented): the n-th emitted point, counted over the whole run, takes
// the n-th point of the R2 low-discrepancy sequence (Roberts 2018: additive recurrence with the
// plastic number, the 2-D generalisation of the golden angle) mapped to azimuth (uniform) and
// elevation (uniform in sin(elevation), i.e. uniform over the solid angle). Like the real
// rosette it never repeats, and coverage of the FoV grows with integration time.
// Other robots are spheres of their radius covered with retro-reflective markers.
// The sensor pose is held for the whole frame (no intra-frame motion); points carry their own
// time stamps at 1/points_per_second spacing.
//
// scan() does not allocate: the caller owns the LidarScan (make it once with make_unique).
// to_hal_frame() turns a scan into the HAL's irbl::hal::LidarFrame (sensor frame, float, 8-bit
// reflectivity), which is what the flight binary receives from the real sensor driver.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/estimation/scan_point.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/models/ray_fan.hpp"
#include "irbl/models/sim_rng.hpp"
#include "irbl/models/world.hpp"

namespace irbl::models {

struct LidarConfig {
  double points_per_second = 40000.0;  ///< sim default; the real MID-360 gives 200,000
  double frame_rate_hz = 10.0;
  double h_fov_deg = 360.0;  ///< centred on the sensor's +x
  double v_min_deg = -7.0;
  double v_max_deg = 52.0;
  double min_range = 0.1;           ///< m (MID-360 blind zone)
  double max_range = 40.0;          ///< m
  double range_noise_sigma = 0.02;  ///< m, Gaussian
  double reflectivity_noise = 3.0;  ///< Livox units, Gaussian
  double dropout_prob = 0.0;        ///< chance a return is lost (misses)
  bool perfect = false;             ///< no noise and no dropout
  /// Mount: sensor frame = body frame * Rz(yaw) * Ry(pitch) * Rx(roll), offset in body frame.
  /// Positive pitch turns the sensor's forward axis downward (right-hand rotation about +y).
  double mount_pitch_rad = 0.0;
  double mount_roll_rad = 0.0;
  double mount_yaw_rad = 0.0;
  Vec3 mount_offset = Vec3::Zero();
  std::uint64_t seed = 1;
};

/// Another robot as the LiDAR sees it.
struct RobotMarker {
  Vec3 centre = Vec3::Zero();
  double radius = 0.2;
  double reflectivity = 230.0;
};

/// What hit a return: >= 0 obstacle index, kSourceGround, or kSourceRobot0 - k for robot k of
/// the `others` span.
inline constexpr std::int32_t kSourceGround = -1;
inline constexpr std::int32_t kSourceRobot0 = -1000;

struct LidarScan {
  std::int64_t t_start_ns = 0;
  Vec3 sensor_position = Vec3::Zero();
  Eigen::Quaterniond sensor_orientation = Eigen::Quaterniond::Identity();
  std::size_t emitted = 0;                                        ///< rays sent this frame
  std::size_t size = 0;                                           ///< returns stored
  std::array<estimation::ScanPoint, cap::kMaxScanPoints> world;   ///< returns in the world frame
  std::array<estimation::ScanPoint, cap::kMaxScanPoints> sensor;  ///< same returns, sensor frame
  std::array<std::int32_t, cap::kMaxScanPoints> source;
  [[nodiscard]] std::span<const estimation::ScanPoint> world_points() const { return {world.data(), size}; }
  [[nodiscard]] std::span<const estimation::ScanPoint> sensor_points() const { return {sensor.data(), size}; }
};

enum class LidarStatus : std::uint8_t { kOk = 0, kBadInput, kTruncated };

/// Copies a scan into the HAL frame format (sensor-frame points, reflectivity rounded to 0..255,
/// dt_ns relative to the scan start).
void to_hal_frame(const LidarScan& scan, hal::LidarFrame* out);

class LidarSim {
 public:
  explicit LidarSim(const LidarConfig& cfg = {});
  [[nodiscard]] const LidarConfig& config() const { return cfg_; }
  /// Rays per frame: points_per_second / frame_rate_hz, at most cap::kMaxScanPoints.
  [[nodiscard]] std::size_t rays_per_frame() const { return rays_per_frame_; }
  [[nodiscard]] std::int64_t frame_period_ns() const;

  /// One frame from the body pose (world frame) at t_ns. `others` are the other robots.
  /// kTruncated when the configured rate asks for more than kMaxScanPoints rays.
  [[nodiscard]] LidarStatus scan(const World& world, const Vec3& body_position,
                                 const Eigen::Quaterniond& body_orientation, std::span<const RobotMarker> others,
                                 std::int64_t t_ns, LidarScan* out);

  /// Unit direction, in the sensor frame, of the n-th emitted ray of the pattern.
  [[nodiscard]] Vec3 pattern_direction(std::uint64_t n) const;
  /// Rays emitted since construction (the pattern index of the next ray).
  [[nodiscard]] std::uint64_t rays_emitted() const { return n_; }
  /// Sensor pose in the world for a body pose.
  void sensor_pose(const Vec3& body_position, const Eigen::Quaterniond& body_orientation, Vec3* position,
                   Eigen::Quaterniond* orientation) const;

 private:
  LidarConfig cfg_;
  std::size_t rays_per_frame_ = 0;
  bool truncated_ = false;
  Eigen::Quaterniond mount_q_ = Eigen::Quaterniond::Identity();
  double az0_ = 0.0, az_span_ = 0.0, s0_ = 0.0, s_span_ = 0.0;
  std::uint64_t n_ = 0;
  SimRng rng_;
  static constexpr std::size_t kNormalTable = 1u << 12;  // standard normals, drawn once (32 KiB)
  static constexpr std::size_t kMaxOtherRobots = 64;     // spheres prepared per frame; more are per ray
  std::array<double, kNormalTable> normals_{};
  RayFan fan_;  // this frame's obstacles by azimuth (one origin per frame)
};

}  // namespace irbl::models
