#pragma once
// c_S: the centroid of the ball S = {q : ||q - p|| < r_s} under the density of eq. (4),
// psi(q) = exp(-||q - p_bar|| / beta) (used by the rules of eqs. 5 and 7).
//
// The problem is symmetric about the axis p_bar -> p (implementation-notes.md), so c_S lies on it.
// We integrate in shells around p_bar: the sphere of radius s about p_bar meets S in a spherical cap
// whose area and first moment are closed-form; that leaves a 1-D integral over s,
//   c_S = p_bar + w * (int psi(s) M(s) ds) / (int psi(s) A(s) ds),   w = (p - p_bar)/||p - p_bar||,
// with, for D = ||p - p_bar|| and a(s) = clamp((s^2 + D^2 - r_s^2) / (2 s D), -1, 1) (cosine of the cap),
//   3D: A(s) = 2 pi s^2 (1 - a),     M(s) = pi s^3 (1 - a^2)
//   2D: A(s) = 2 s acos(a),          M(s) = 2 s^2 sqrt(1 - a^2)      (disc of radius r_s in the plane)
// evaluated by composite Gauss-Legendre (8 nodes per panel, panels ~beta wide, split at the kink
// s = |r_s - D| and cut where psi has decayed by e^-60).
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

/// c_S for the ball (planar = false) or the disc in the plane z = p.z (planar = true; p_bar is
/// then taken in that plane). beta must be > 0; returns p when p_bar ~ p (the symmetric case).
[[nodiscard]] Vec3 ball_centroid(const Vec3& p, double r_s, const Vec3& p_bar, double beta, bool planar);

}  // namespace irbl::cell
