#pragma once
// PipelineConfig::mpc_cell_check's test: does the MPC's plan leave B, the cell of the last cell
// step? B's faces (obstacles, neighbours, geofence) and its ball bound where the robot's centre
// may go, so a plan that leaves them by more than the reference already does runs too fast.
#include <algorithm>
#include <cstddef>

#include "irbl/cell/cell_region.hpp"
#include "irbl/control/mpc_types.hpp"

namespace irbl::pipeline {

/// How far q lies outside B (<= 0 inside): the largest of the face distances and the ball excess.
inline double outside_of(const cell::CellRegion& b, const Vec3& q) {
  double out = (q - b.center).norm() - b.radius;
  for (const geom::HalfSpace& h : b.faces) out = std::max(out, h.signed_distance(q));
  return out;
}

/// True when a node of `plan` no later than `horizon_s` lies outside B by more than `tolerance`
/// and more than the reference position `ref_p` does (a reference outside B may move back in).
/// Every node of the returned plan counts, converged or not: a fallback plan that leaves B is no
/// more trusted than a converged one.
template <std::size_t N>
bool plan_leaves_cell(const cell::CellRegion& b, const control::MpcCommand<N>& plan, const Vec3& ref_p,
                      double horizon_s, double tolerance) {
  const double allowed = std::max(tolerance, outside_of(b, ref_p)) + 1e-9;
  for (std::size_t k = 0; k < N && plan.t[k] <= horizon_s; ++k) {
    const Vec3 q(plan.node[0][k].p, plan.node[1][k].p, plan.node[2][k].p);
    if (outside_of(b, q) > allowed) return true;
  }
  return false;
}

}  // namespace irbl::pipeline
