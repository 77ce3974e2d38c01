#pragma once
// Sensor field of view FoV = {f_x, f_z, f_a} (degrees) of the paper (sec. III-A, Fig. 4) and the
// membership test used for W = B ∩ FoV.
//
// Interpretation, in the robot's yaw frame: x axis = the horizontal part of the
// heading h, z axis = world +z, y = z × x. A point q (relative to the robot p) is visible when
//   |azimuth(q)| <= f_x / 2                      (f_x >= 360: no horizontal limit)
//   elevation(q) in [f_a - f_z/2, f_a + f_z/2]   (f_z >= 360: no vertical limit;
//                                                 f_z == 0: planar FoV, the 2D case, where the
//                                                 cell itself is planar and no vertical limit applies)
// The elevation window is clamped to [-90, 90] degrees. q == p and points straight above/below p
// (azimuth undefined) count as azimuth 0. With this reading the paper's presets are:
//   lim  {180, 59, -20}: front half, elevation in [-49.5, 9.5] deg (the real sensor, tilted down)
//   half {180, 180, -90}: front half, elevation in [-90, 0]: the lower front quarter-space
//   full {180, 360, 0}:  front half-space, no vertical limit
//   2d   {360, 0, 0}:    everything, planar (RBL-2D)
#include <cmath>
#include <numbers>

#include "irbl/cell/sensor_band.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

struct FieldOfView {
  double fx_deg = 180.0;  ///< horizontal FoV f_x
  double fz_deg = 180.0;  ///< vertical FoV f_z (0 = planar, >= 360 = unlimited)
  double fa_deg = -90.0;  ///< sensor pitch f_a relative to the body frame

  [[nodiscard]] static constexpr FieldOfView lim() { return {180.0, 59.0, -20.0}; }
  [[nodiscard]] static constexpr FieldOfView half() { return {180.0, 180.0, -90.0}; }
  [[nodiscard]] static constexpr FieldOfView full() { return {180.0, 360.0, 0.0}; }
  [[nodiscard]] static constexpr FieldOfView planar_2d() { return {360.0, 0.0, 0.0}; }

  [[nodiscard]] bool planar() const { return fz_deg == 0.0; }
  /// cos(f_x / 2): the threshold of the heading test of step (v) and eq. (10).
  [[nodiscard]] double cos_half_horizontal() const {
    return fx_deg >= 360.0 ? -1.0 : std::cos(0.5 * fx_deg * std::numbers::pi / 180.0);
  }
};

/// The elevations (deg, world frame) W may span: the preset's window [f_a - f_z/2, f_a + f_z/2]
/// clamped to [-90, 90] (f_z >= 360: all), cut to `band` unless it is unlimited. Disjoint windows
/// give an empty one (min > max: only p itself). A planar FoV (the 2D cell) gives all elevations:
/// no vertical limit applies there.
[[nodiscard]] SensorBand elevation_window(const FieldOfView& fov, const SensorBand& band = {});

/// The FoV placed at a robot pose: precomputed frame and thresholds, so contains() is a few dot
/// products (no trigonometry per sample).
class FovFrame {
 public:
  /// `heading` need not be unit nor horizontal; its horizontal part sets the yaw. When that part is
  /// ~0 the frame falls back to world +x (callers pass a sane heading; see Cell). `band` further
  /// limits the elevation to what the sensor sees (sensor_band.hpp); a planar FoV ignores it.
  FovFrame(const Vec3& origin, const Vec3& heading, const FieldOfView& fov, const SensorBand& band = {});

  [[nodiscard]] bool contains(const Vec3& q) const;
  [[nodiscard]] const Vec3& x_axis() const { return x_; }
  [[nodiscard]] const Vec3& y_axis() const { return y_; }

 private:
  Vec3 origin_;
  Vec3 x_;
  Vec3 y_;
  bool azimuth_unlimited_;
  double cos_half_azimuth_;
  bool elevation_unlimited_;
  double sin_elevation_lo_;
  double sin_elevation_hi_;
};

}  // namespace irbl::cell
