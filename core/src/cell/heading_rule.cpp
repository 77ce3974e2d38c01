#include "irbl/cell/heading_rule.hpp"

namespace irbl::cell {

HeadingDecision heading_rule(const Vec3& p, const Vec3& heading, const Vec3& c_b, const Vec3& proj_w,
                             double cos_half_fx) {
  HeadingDecision out;
  const Vec3 to_c = c_b - p;
  const double len = to_c.norm();
  out.desired_heading = len > 1e-6 ? Vec3(to_c / len) : heading;  // eq. (9)
  out.advance = cos_half_fx <= -1.0 || heading.dot(out.desired_heading) > cos_half_fx;
  out.desired_position = out.advance ? proj_w : p;  // eq. (10)
  return out;
}

}  // namespace irbl::cell
