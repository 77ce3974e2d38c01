#pragma once
// Fixed-size Seidel randomised linear programs in 3D and 4D (Seidel 1991), for CIRI and MVIE:
// feasibility, extreme points and the deepest interior point (Chebyshev centre) of an H-polytope.
//
// Every LP is solved inside the box |x_k| <= kLpBox, so it always has an optimum; a solution on
// that box is reported kUnbounded. The constraint order is shuffled by a seeded xorshift generator,
// so a call is deterministic for a given seed. Workspace (one projected copy of the constraints per
// recursion level) lives on the caller's stack: no heap, ever.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/ellipsoid.hpp"
#include "irbl/geometry/halfspace.hpp"
#include "irbl/geometry/polytope.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::geom {

enum class LpStatus : std::uint8_t {
  kOptimal = 0,
  kInfeasible,    ///< the half-spaces have an empty intersection
  kUnbounded,     ///< the optimum lies on the kLpBox bounding box (x is that box point)
  kInvalidInput,  ///< NaN/inf data, a zero normal or more than cap::kMaxLpConstraints half-spaces
};

constexpr const char* to_string(LpStatus s) {
  switch (s) {
    case LpStatus::kOptimal: return "optimal";
    case LpStatus::kInfeasible: return "infeasible";
    case LpStatus::kUnbounded: return "unbounded";
    case LpStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

/// Half-size of the box every LP is solved in [m]. Coordinates of the problems are metres in a
/// robot-local frame, far below this.
inline constexpr double kLpBox = 1.0e4;
/// Feasibility tolerance on n . x - d (metres, unit normals).
inline constexpr double kLpTolerance = 1.0e-9;
/// Default seed of the shuffling generator.
inline constexpr std::uint64_t kLpDefaultSeed = 0x9E3779B97F4A7C15ull;

/// Small deterministic generator (xorshift64*): no <random> state, no heap.
class XorShift64 {
 public:
  explicit XorShift64(std::uint64_t seed) : s_(seed == 0 ? kLpDefaultSeed : seed) {}
  std::uint64_t next() {
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    return s_ * 0x2545F4914F6CDD1Dull;
  }
  /// Uniform in [0, n) (n > 0); the modulo bias is irrelevant for shuffling.
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % static_cast<std::uint64_t>(n)); }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }

 private:
  std::uint64_t s_;
};

/// min c . x  s.t.  n_i . x <= d_i for every hs[i] (and |x_k| <= kLpBox).
/// On kOptimal/kUnbounded x is the optimum; on other statuses x is untouched.
[[nodiscard]] LpStatus solve_lp3(const Vec3& c, std::span<const HalfSpace> hs, Vec3& x,
                                 std::uint64_t seed = kLpDefaultSeed);

/// Deepest interior point: max r s.t. n_i . x + r ||n_i|| <= d_i (a 4D LP in (x, r)).
/// kInfeasible when the polytope has no interior (radius <= kLpTolerance); kUnbounded when the
/// polytope is unbounded in a way that lets the ball grow to the LP box.
[[nodiscard]] LpStatus chebyshev_center(std::span<const HalfSpace> hs, Vec3& center, double& radius,
                                        std::uint64_t seed = kLpDefaultSeed);
[[nodiscard]] LpStatus chebyshev_center(const Polytope& p, Vec3& center, double& radius);

/// Generic 4D form used by chebyshev_center: min c . y s.t. a_i . y <= b_i.
struct HalfSpace4 {
  Vec4 a = Vec4::Zero();
  double b = 0.0;
};
[[nodiscard]] LpStatus solve_lp4(const Vec4& c, std::span<const HalfSpace4> hs, Vec4& y,
                                 std::uint64_t seed = kLpDefaultSeed);

enum class RedundancyStatus : std::uint8_t {
  kOk = 0,
  kEmpty,         ///< the polytope is empty: nothing was removed
  kInvalidInput,  ///< NaN/inf or zero normal: nothing was removed
};

/// Redundancy removal on a plain array: moves the faces that bound the set to the front (order
/// kept) and sets `kept`. A face is redundant when max n_i . x over the other kept faces is
/// <= d_i + tol (one 3D LP per face); of exact duplicates one copy stays. On kEmpty/kInvalidInput
/// nothing is moved and kept = faces.size(). `inscribed` (optional, e.g. the MVIE of the faces)
/// replaces the Chebyshev centre of the LP-free certificate with a point of each face shaped by
/// the set, which certifies more faces and needs no 4D LP.
[[nodiscard]] RedundancyStatus compact_nonredundant_faces(std::span<HalfSpace> faces, std::size_t& kept,
                                                          double tol = 1e-9, const Ellipsoid* inscribed = nullptr);

/// Removes every face that does not change the set (see compact_nonredundant_faces).
template <std::size_t F>
[[nodiscard]] RedundancyStatus remove_redundant_faces(HPolytope<F>& p, std::size_t* removed = nullptr,
                                                      double tol = 1e-9) {
  std::size_t kept = p.size();
  const RedundancyStatus s = compact_nonredundant_faces(p.faces().span(), kept, tol);
  if (removed != nullptr) *removed = p.size() - kept;
  p.faces().truncate(kept);
  return s;
}

}  // namespace irbl::geom
