#pragma once
// The local point of interest p_bar of eq. (7).
//
// Readings (implementation-notes.md):
// - R(pi/2 - varepsilon) wp rotates the waypoint about the robot in the horizontal plane: the rotated
//   target is p + Rz(+-(pi/2 - varepsilon)) (wp - p), counter-clockwise seen from above by default
//   (one right-hand rule shared by all robots); the vertical offset is kept.
// - p_bar relaxes exponentially to the rotated target when ||c_B - p|| < d3 and ||c_B - c_S|| > d4,
//   otherwise to wp; the linear law is integrated exactly over the cell period.
// - Reset: "p_bar = wp if ||p - c_bar_B|| > ||p - c_B|| while p_bar = R wp". Since p_bar only
//   approaches R wp asymptotically, "p_bar = R wp" is read as "p_bar is in rotated mode" (its target
//   was the rotated waypoint on the previous step). c_bar_B is the centroid with p_bar = wp.
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

struct WaypointRuleState {
  Vec3 p_bar = Vec3::Zero();
  bool rotated = false;  ///< p_bar's target on the last step was the rotated waypoint
};

/// p + Rz(angle)(wp - p), angle = +-(pi/2 - varepsilon) (eq. 7's R(pi/2 - varepsilon) wp).
[[nodiscard]] Vec3 rotated_waypoint(const Vec3& p, const Vec3& wp, double rotation_offset, bool counter_clockwise);

/// First case of eq. (7): ||c_B - p|| < d3 and ||c_B - c_S|| > d4.
[[nodiscard]] bool rotation_active(const Vec3& p, const Vec3& c_b, const Vec3& c_s, double d3, double d4);

/// The reset of eq. (7): ||p - c_bar_B|| > ||p - c_B|| and p_bar = R(pi/2 - varepsilon) wp, the
/// latter read as ||p_bar - rotated|| <= tolerance ||rotated - p|| (`rotated` from rotated_waypoint).
[[nodiscard]] bool p_bar_reset_due(const WaypointRuleState& s, const Vec3& p, const Vec3& c_b, const Vec3& c_b_bar,
                                   const Vec3& rotated, double tolerance);

/// One cell period of eq. (7)'s first line: p_bar <- target + (p_bar - target) exp(-k_wp dt),
/// target = rotated waypoint when `rotate`, else wp. Sets state.rotated = rotate.
void advance_p_bar(WaypointRuleState& s, const Vec3& p, const Vec3& wp, bool rotate, double rotation_offset,
                   bool counter_clockwise, double k_wp, double dt);

}  // namespace irbl::cell
