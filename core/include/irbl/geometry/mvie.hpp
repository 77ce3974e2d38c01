#pragma once
// Maximum-volume inscribed ellipsoid (MVIE) of a bounded H-polytope, fixed memory.
//
// E = { c + L u : ||u|| <= 1 }, L lower-triangular with positive diagonal. E lies in the
// half-space {n . q <= d} iff ||L^T n|| + n . c <= d, which is convex in (c, L); so is -log det L =
// -sum log L_jj. The MVIE is therefore the convex programme
//     min -sum_j log L_jj   s.t.  ||L^T n_i|| + n_i . c <= d_i,
// in 9 unknowns, solved here by a primal log-barrier path-following Newton method (Boyd &
// Vandenberghe ch. 11): start at the Chebyshev ball (4D Seidel LP) shrunk by 10 %, minimise
// t f0 - sum log(slack_i) by damped Newton (9x9 LLT) for t = t0, mu t0, ..., stop when the
// barrier's duality gap m/t is below `gap` (log-volume accuracy). Between two weights a step along
// the central path's tangent (H dx/dt = -grad f0, the last Newton factor reused) starts the next
// centring closer. Every iterate is strictly inscribed, so an early stop (kNotConverged) still
// returns a valid inscribed ellipsoid.
//
// Seed segment: the MVIE here is the plain MVIE of the polytope (the FIRI choice, Wang et al.
// 2024). CIRI guarantees that the *polytope* contains the seed segment (its half-spaces are
// corrected for that), which is what the safety argument needs; the ellipsoid is only the
// ordering metric of the next iteration. See ciri_polytope.hpp.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/geometry/ellipsoid.hpp"
#include "irbl/geometry/halfspace.hpp"
#include "irbl/geometry/polytope.hpp"

namespace irbl::geom {

enum class MvieStatus : std::uint8_t {
  kOk = 0,
  kNotConverged,  ///< iteration budget spent: the ellipsoid is strictly inscribed, not optimal
  kInfeasible,    ///< the polytope has no interior (empty or flat)
  kInvalidInput,  ///< NaN/inf, zero normal, too many faces, or an unbounded polytope
};

constexpr const char* to_string(MvieStatus s) {
  switch (s) {
    case MvieStatus::kOk: return "ok";
    case MvieStatus::kNotConverged: return "not_converged";
    case MvieStatus::kInfeasible: return "infeasible";
    case MvieStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

struct MvieParams {
  /// Target duality gap of the barrier in log det L (1e-3 -> volume within ~0.1 % of optimal).
  double gap = 1e-3;
  /// Barrier weight growth per outer step.
  double mu = 12.0;
  /// Total Newton steps over all outer steps.
  std::size_t max_newton_steps = 120;
  /// Duality gap the path starts at when a warm start is accepted (1 = as from the ball).
  double warm_gap = 1.0;
  /// Start from the warm start (shrunk to fit) without the Chebyshev LP when it keeps at least
  /// trust_warm_scale of its size. Only for callers whose polytopes are bounded and non-empty by
  /// construction (CIRI: bounds box, seeds inside): unboundedness is then not detected.
  bool trust_warm_start = false;
  double trust_warm_scale = 0.5;
};

struct MvieInfo {
  std::uint32_t newton_steps = 0;
  std::uint32_t outer_steps = 0;
  double chebyshev_radius = 0.0;  ///< 0 when a trusted warm start skipped the Chebyshev LP
};

/// MVIE of {q : n_i . q <= d_i}. At most cap::kMaxLpConstraints faces; the polytope must be
/// bounded. `warm_start`, shrunk about its centre to lie strictly inside, is the starting point
/// when it is larger than the Chebyshev ball (or see MvieParams::trust_warm_start). On
/// kInfeasible/kInvalidInput `out` is untouched.
[[nodiscard]] MvieStatus mvie(std::span<const HalfSpace> faces, Ellipsoid& out, const MvieParams& params = {},
                              const Ellipsoid* warm_start = nullptr, MvieInfo* info = nullptr);

template <std::size_t F>
[[nodiscard]] MvieStatus mvie(const HPolytope<F>& p, Ellipsoid& out, const MvieParams& params = {},
                              const Ellipsoid* warm_start = nullptr, MvieInfo* info = nullptr) {
  return mvie(p.faces().span(), out, params, warm_start, info);
}

/// max_i ( ||L^T n_i|| + n_i . c - d_i ): <= 0 iff the ellipsoid is inside every half-space.
[[nodiscard]] double ellipsoid_max_violation(std::span<const HalfSpace> faces, const Ellipsoid& e);

}  // namespace irbl::geom
