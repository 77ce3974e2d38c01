#pragma once
// SensorBand: the band of elevations the robot's own sensor sees at every azimuth, so that W
// (sec. III-A, step iv) never reaches into space the sensor cannot see.
//
// The paper's FoV presets {f_x, f_z, f_a} say what the cell may use; they are an ablation and do not
// have to match the sensor on board. Our sensor is a Livox MID-360 (360 x -7..52 deg upright): with
// the full or half preset W held points down to -90 deg, below the sensor's window, and in Table 2
// (full, delta 1) a robot descended onto one 37-47 deg below it that it could not see. PX4's
// collision prevention refuses motion toward directions without sensor data (CP_GO_NO_DATA = 0);
// this is that rule for the cell: a sample of B is in W only if its elevation from p is inside the
// band as well as inside the FoV preset.
//
// The band is taken in the world frame for a level vehicle (the body's tilt, a few degrees in
// cruise, is not added): a 360-degree sensor's coverage then depends on elevation only, whatever the
// yaw. from_mount() computes it for a sensor window [v_min, v_max] (sensor frame) rotated by the
// mount: the elevations covered at every world azimuth, e.g. [-7, 52] upright, [-52, 7] inverted
// (roll 180 deg) and [-7 + t, 52 - t] pitched by t.
#include <Eigen/Geometry>

#include "irbl/geometry/types.hpp"

namespace irbl::cell {

struct SensorBand {
  double elevation_min_deg = -90.0;  ///< lowest elevation seen at every azimuth (deg, world frame)
  double elevation_max_deg = 90.0;   ///< highest

  /// No limit: the default (and the planar cell, where elevation does not apply).
  [[nodiscard]] bool unlimited() const { return !(elevation_min_deg > -90.0) && !(elevation_max_deg < 90.0); }
  /// Finite, inside [-90, 90], and min < max.
  [[nodiscard]] bool valid() const;
  /// Whether a robot at `from` with this band sees `to`: its elevation from `from` is inside the
  /// band (closed). An unlimited band sees everything, and so does a robot at `to` itself.
  [[nodiscard]] bool sees(const Vec3& from, const Vec3& to) const;

  /// The band covered at every azimuth by a 360-degree sensor whose window is [v_min_deg, v_max_deg]
  /// in its own frame, mounted with rotation `mount` (sensor to body) on a level body. Sampled on a
  /// 1 deg azimuth x 0.25 deg elevation grid and rounded inward, so the band is never wider than the
  /// true one. An empty band (no elevation seen at every azimuth) gives min = max = 0.
  [[nodiscard]] static SensorBand from_mount(const Eigen::Quaterniond& mount, double v_min_deg, double v_max_deg);
};

}  // namespace irbl::cell
