#pragma once
// H-polytope: the intersection of at most F half-spaces, in fixed memory.
#include <cstddef>
#include <limits>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/halfspace.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::geom {

template <std::size_t F>
class HPolytope {
 public:
  static constexpr std::size_t kMaxFaces = F;

  [[nodiscard]] ContainerStatus add(const HalfSpace& h) { return faces_.push_back(h); }
  void clear() { faces_.clear(); }
  [[nodiscard]] std::size_t size() const { return faces_.size(); }
  [[nodiscard]] bool empty() const { return faces_.empty(); }
  [[nodiscard]] const HalfSpace& operator[](std::size_t i) const { return faces_[i]; }
  [[nodiscard]] HalfSpace& operator[](std::size_t i) { return faces_[i]; }
  [[nodiscard]] const StaticVector<HalfSpace, F>& faces() const { return faces_; }
  [[nodiscard]] StaticVector<HalfSpace, F>& faces() { return faces_; }

  /// Largest signed distance over the faces: <= 0 inside, > 0 outside (-inf when unbounded/empty).
  [[nodiscard]] double max_violation(const Vec3& q) const {
    double worst = -std::numeric_limits<double>::infinity();
    for (const HalfSpace& h : faces_) {
      const double s = h.signed_distance(q);
      if (s > worst) worst = s;
    }
    return worst;
  }
  [[nodiscard]] bool contains(const Vec3& q, double tol = 0.0) const { return max_violation(q) <= tol; }

  /// Adds the six faces of the axis-aligned box [lo, hi]. kFull when they do not fit.
  [[nodiscard]] ContainerStatus add_box(const Vec3& lo, const Vec3& hi) {
    if (faces_.size() + 6 > F) return ContainerStatus::kFull;
    for (int a = 0; a < 3; ++a) {
      HalfSpace up;
      up.n = Vec3::Unit(a);
      up.d = hi[a];
      HalfSpace down;
      down.n = -Vec3::Unit(a);
      down.d = -lo[a];
      (void)faces_.push_back(up);
      (void)faces_.push_back(down);
    }
    return ContainerStatus::kOk;
  }

 private:
  StaticVector<HalfSpace, F> faces_;
};

using Polytope = HPolytope<cap::kMaxPolytopeFaces>;

}  // namespace irbl::geom
