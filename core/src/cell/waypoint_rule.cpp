#include "irbl/cell/waypoint_rule.hpp"

#include <cmath>
#include <numbers>

namespace irbl::cell {

Vec3 rotated_waypoint(const Vec3& p, const Vec3& wp, double rotation_offset, bool counter_clockwise) {
  const double angle = (counter_clockwise ? 1.0 : -1.0) * (0.5 * std::numbers::pi - rotation_offset);
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const Vec3 v = wp - p;
  return p + Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

bool rotation_active(const Vec3& p, const Vec3& c_b, const Vec3& c_s, double d3, double d4) {
  return (c_b - p).norm() < d3 && (c_b - c_s).norm() > d4;
}

bool p_bar_reset_due(const WaypointRuleState& s, const Vec3& p, const Vec3& c_b, const Vec3& c_b_bar,
                     const Vec3& rotated, double tolerance) {
  const bool at_rotated = (s.p_bar - rotated).norm() <= tolerance * (rotated - p).norm();
  return s.rotated && at_rotated && (p - c_b_bar).norm() > (p - c_b).norm();
}

void advance_p_bar(WaypointRuleState& s, const Vec3& p, const Vec3& wp, bool rotate, double rotation_offset,
                   bool counter_clockwise, double k_wp, double dt) {
  const Vec3 target = rotate ? rotated_waypoint(p, wp, rotation_offset, counter_clockwise) : wp;
  s.p_bar = target + (s.p_bar - target) * std::exp(-k_wp * dt);
  s.rotated = rotate;
}

}  // namespace irbl::cell
