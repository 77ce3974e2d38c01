#pragma once
// Moving waypoint wp_i (paper sec. III, Fig. 6; the p-bar target of eq. 7): the point of the
// current path a look-ahead distance beyond the robot's projection on it, never farther than r_s
// from the robot, and clamped to free space.
//
// 1. s_p = arc length of the robot's projection on the path; candidate = point at s_p + lookahead
//    (the path end if shorter), but not past the first interior vertex (corner) beyond
//    s_p + corner_lookahead when that is set.
// 2. If the path leaves the ball of radius r_s around the robot between the projection and the
//    candidate, wp is that first exit point (so the path from the projection to wp stays inside the
//    sensing ball). If even the projection is farther than r_s (robot far off the path),
//    wp = robot + r_s * unit(projection - robot).
// 3. If wp is blocked on the map (occupied/inflated or outside: map.blocked_at()), it steps back
//    along the path toward the projection by `clamp_step` until a free point; failing that, the
//    robot position (status kNoFreePoint).
//
// Map requirement: bool blocked_at(const Vec3&) const.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/map/path_geometry.hpp"
#include "irbl/map/voxel_key.hpp"

namespace irbl::map {

struct WaypointConfig {
  double lookahead = 2.0;    ///< [m] beyond the projection, along the path
  /// [m] corner cap (0: off). The planner's path is line-of-sight shortened, so its interior
  /// vertices are corners: wp does not pass the first corner lying more than this beyond the
  /// projection. On straight stretches wp runs the full look-ahead ahead; before a turn it waits
  /// at the corner, so the straight line robot -> wp does not cut through what the path avoids.
  double corner_lookahead = 0.0;
  double r_s = 5.0;          ///< [m] sensing radius: wp is never farther from the robot
  double clamp_step = 0.1;   ///< [m] step of the walk back to free space
};

enum class WaypointStatus : std::uint8_t {
  kOk = 0,
  kBadInput,      ///< non-finite robot position or config: wp = robot (if finite) or zero
  kEmptyPath,     ///< no path: wp = robot
  kNoFreePoint,   ///< no free point between projection and candidate: wp = robot
};

struct WaypointResult {
  WaypointStatus status = WaypointStatus::kBadInput;
  Vec3 wp = Vec3::Zero();
  double arc = 0.0;               ///< arc length of wp on the path (projection arc if off-path clamp)
  bool limited_by_r_s = false;    ///< step 2 moved it
  bool moved_to_free = false;     ///< step 3 moved it
};

/// Steps 1 and 2 (no map): pure geometry.
[[nodiscard]] WaypointResult waypoint_on_path(std::span<const Vec3> path, const Vec3& robot, const WaypointConfig& cfg);

template <typename Map>
[[nodiscard]] WaypointResult select_waypoint(std::span<const Vec3> path, const Vec3& robot, const WaypointConfig& cfg,
                                             const Map& map) {
  WaypointResult r = waypoint_on_path(path, robot, cfg);
  if (r.status != WaypointStatus::kOk) return r;
  if (!map.blocked_at(r.wp)) return r;
  r.moved_to_free = true;
  if (r.limited_by_r_s && project_on_path(path, robot).distance > cfg.r_s) {
    // Off-path radial clamp: walk back toward the robot.
    const Vec3 from = r.wp;
    const double len = (from - robot).norm();
    for (double s = cfg.clamp_step; s < len; s += cfg.clamp_step) {
      const Vec3 q = from + (robot - from) * (s / len);
      if (!map.blocked_at(q)) {
        r.wp = q;
        return r;
      }
    }
  } else {
    const double s_p = project_on_path(path, robot).arc;
    for (double s = r.arc - cfg.clamp_step; s >= s_p - 1e-12; s -= cfg.clamp_step) {
      const Vec3 q = point_at_arc(path, s);
      if (!map.blocked_at(q)) {
        r.wp = q;
        r.arc = s;
        return r;
      }
    }
  }
  r.wp = robot;
  r.status = WaypointStatus::kNoFreePoint;
  return r;
}

}  // namespace irbl::map
