#pragma once
// Set A: the 3D convex weighted Voronoi decomposition (CWVD) of eqs. (1)-(3).
//
// With u = (p_j - p_i)/d, d = ||p_j - p_i||, Delta = delta_i + delta_j:
//   p~_i = p_i + Delta u, p~_j = p_j - Delta u                                  (eq. 2)
//   n = p~_j - p~_i = (d - 2 Delta) u (not normalised), a = p~_i + epsilon n
//   H1 = {q : n.(q - a) <= 0},  H2 = {q : n.(q - p~_j) > 0}                     (eq. 1)
//   A_i = H1 if ||p~_i - p_i|| (= Delta) <= ||p~_j - p_i|| (= |d - Delta|), else H2   (eq. 3)
// Written with the unit normal u (outward), both cases are u.q <= u.p_i + offset with
//   offset = Delta + epsilon (d - 2 Delta)   for d >= 2 Delta (H1; = d/2 when epsilon = 1/2)
//   offset = d - Delta                        for d <  2 Delta (H2: the boundary is Delta from p_j)
// which agree at d = 2 Delta (where n = 0 and the literal H1 would be all of R^3).
// Properties (implementation-notes.md): for d >= Delta every q in A_i has ||q - p_j|| >= Delta, and
// the cells of i and j computed from each other's positions are disjoint when epsilon <= 1/2
// (epsilon > 1/2 overlaps them for d > 2 Delta, which is why CellParams refuses it).
// The strict inequality of H2 is taken closed (sets of measure zero do not change a centroid).
#include <cstdint>

#include "irbl/geometry/halfspace.hpp"

namespace irbl::cell {

enum class CwvdStatus : std::uint8_t {
  kOk,
  kInvalidInput,  ///< non-finite position/radius or negative radius
  kCoincident,    ///< ||p_j - p_i|| ~ 0: no separating direction
  kInsideDelta,   ///< d < Delta: already in collision; the face is valid but excludes p_i itself
};

/// Outward CWVD face of robot i against neighbour j (eqs. 1-3). On kInvalidInput/kCoincident *out is
/// left untouched.
[[nodiscard]] CwvdStatus cwvd_halfspace(const Vec3& p_i, double delta_i, const Vec3& p_j, double delta_j,
                                        double epsilon, geom::HalfSpace* out);

}  // namespace irbl::cell
