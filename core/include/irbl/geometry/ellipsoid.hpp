#pragma once
// Ellipsoid E = { c + L u : ||u|| <= 1 } with L lower-triangular, positive diagonal (the Cholesky-
// like shape factor used by MVIE). Volume = (4/3) pi det(L).
#include <cmath>
#include <numbers>

#include "irbl/geometry/types.hpp"

namespace irbl::geom {

struct Ellipsoid {
  Vec3 c = Vec3::Zero();
  Mat3 L = Mat3::Identity();

  [[nodiscard]] double volume() const { return 4.0 / 3.0 * std::numbers::pi * L.diagonal().prod(); }
  /// ||L^{-1}(q - c)||: < 1 inside, 1 on the surface. The ellipsoid metric used by CIRI's ordering.
  [[nodiscard]] double metric_distance(const Vec3& q) const {
    return L.triangularView<Eigen::Lower>().solve(q - c).norm();
  }
  [[nodiscard]] bool contains(const Vec3& q, double tol = 0.0) const { return metric_distance(q) <= 1.0 + tol; }
};

}  // namespace irbl::geom
