#pragma once
// Step (v) of sec. III and the MPC targets of eqs. (9)-(10):
//   h^D = (c_B - p) / ||c_B - p||
//   p^D = proj_W(c_B) if <h, h^D> > cos(f_x / 2), else p (hold position and turn toward c_B).
// When ||c_B - p|| is tiny the last heading is kept (no division by ~0) and the robot "advances" to
// proj_W(c_B), which is then ~p anyway. With f_x >= 360 the test always passes (RBL-2D).
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

struct HeadingDecision {
  Vec3 desired_heading = Vec3::UnitX();  ///< h^D (eq. 9), unit
  Vec3 desired_position = Vec3::Zero();  ///< p^D (eq. 10)
  bool advance = false;                  ///< the heading test passed: p^D = proj_W(c_B)
};

/// `heading` is the current unit heading h (3D, as given); cos_half_fx = cos(f_x / 2) (-1 for 360).
[[nodiscard]] HeadingDecision heading_rule(const Vec3& p, const Vec3& heading, const Vec3& c_b, const Vec3& proj_w,
                                           double cos_half_fx);

}  // namespace irbl::cell
