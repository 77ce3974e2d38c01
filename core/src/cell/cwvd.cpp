#include "irbl/cell/cwvd.hpp"

#include <cmath>

namespace irbl::cell {

CwvdStatus cwvd_halfspace(const Vec3& p_i, double delta_i, const Vec3& p_j, double delta_j, double epsilon,
                          geom::HalfSpace* out) {
  if (!p_i.allFinite() || !p_j.allFinite() || !std::isfinite(delta_i) || !std::isfinite(delta_j) || delta_i < 0.0 ||
      delta_j < 0.0 || !std::isfinite(epsilon)) {
    return CwvdStatus::kInvalidInput;
  }
  const Vec3 diff = p_j - p_i;
  const double d = diff.norm();
  if (!(d > 1e-9)) return CwvdStatus::kCoincident;
  const Vec3 u = diff / d;
  const double big_delta = delta_i + delta_j;  // Delta_ij (eq. 2)
  // eq. (3): H1 when Delta <= |d - Delta|, i.e. d >= 2 Delta (for d > 0); otherwise H2.
  const double offset = d >= 2.0 * big_delta ? big_delta + epsilon * (d - 2.0 * big_delta)  // H1 through a
                                             : d - big_delta;                               // H2 through p~_j
  out->n = u;
  out->d = u.dot(p_i) + offset;
  return d < big_delta ? CwvdStatus::kInsideDelta : CwvdStatus::kOk;
}

}  // namespace irbl::cell
