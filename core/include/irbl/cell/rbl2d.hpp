#pragma once
// RBL-2D baseline (Boldrer et al. 2025, the paper's "RBL" rows): the same cell step
// restricted to the plane of the robot (S becomes the disc of radius r_s at z = p.z, B its slice),
// FoV {360, 0, 0} (W = B: the heading test always passes), and p_bar = the goal (no replanner, no
// rotation rule of eq. 7). beta keeps the rules of eqs. (5)-(6). Shares all code with Cell.
#include "irbl/cell/cell.hpp"

namespace irbl::cell {

/// `base` with the RBL-2D restrictions applied.
[[nodiscard]] inline CellParams rbl2d_params(CellParams base) {
  base.mode = CellMode::kRbl2D;
  base.fov = FieldOfView::planar_2d();
  return base;
}

class Rbl2dCell {
 public:
  /// `in.waypoint` is the goal; params are taken through rbl2d_params().
  [[nodiscard]] CellStatus step(const CellInput& in, const CellParams& params, CellOutput& out) {
    return cell_.step(in, rbl2d_params(params), out);
  }
  void reset() { cell_.reset(); }
  [[nodiscard]] const Cell& cell() const { return cell_; }

 private:
  Cell cell_;
};

}  // namespace irbl::cell
