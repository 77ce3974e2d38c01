#pragma once
// CIRI: configuration-space iterative regional inflation (Ren et al. 2025, the SUPER planner),
// the set C of the paper (sec. III-A, "we rely on the CIRI method"): a convex polytope around the
// seed segment {s_a, s_b} that keeps a robot of radius delta (robot_radius) clear of every
// obstacle point. Built on FIRI (Wang et al. 2024, "Fast Iterative Region Inflation").
//
// Start (CiriParams::start): kLineSeed, the original CIRI's first step, grows an ellipsoid about
// the seed segment until it touches the delta-inflated points: the capsule ellipsoid (half-axes
// |ab|/2 + rho0 along the segment, rho0 across, rho0 = the segment's clearance minus delta), then
// the cross axes one after the other, then the axis along the segment, each to the first point
// pulled delta toward the segment. kNeedle is the thin ellipsoid of initial_radius. On the shared
// scenes (tests/geometry/data/ciri_scenes, BM_CiriSharedScenes) the line seed gives 2-4x the
// needle's volume at the same iterations.
//
// Algorithm (per iteration k, from that ellipsoid):
//  (a) Separation. Points are taken greedily in increasing ellipsoid metric ||L^-1 (o - c)||. For a
//      point o not yet separated, the half-space has the normal of the ellipsoid scaled to pass
//      through o (n ~ (L L^T)^-1 (o - c)), shifted to be tangent to the sphere (o, delta):
//      n . q <= n . o - delta. If that half-space would leave s_a or s_b less than seed_margin
//      inside, its normal is rotated toward n* = (o - q*)/||o - q*|| (q* = point of the segment
//      nearest o; n* always keeps the whole segment >= seed_margin inside because the segment is
//      >= delta + seed_margin from o) by bisection on the blend (1-t) n + t n*. Every point whose
//      sphere lies outside the new half-space (n . o_j - d >= delta) is dropped.
//  (b) MVIE of bounds ∩ those half-spaces (our barrier-Newton solver, mvie.hpp). The seed
//      segment is guaranteed in the *polytope* by (a); the ellipsoid itself is the plain MVIE
//      (FIRI's choice): it need not contain the segment.
//  Stop after max_iterations or when the MVIE volume grows by less than min_volume_gain
//  (relative). The output is the iteration with the largest MVIE, redundant faces removed (a face
//  stays when its plane, cut by all the other faces, keeps a polygon of positive area) except
//  those that are the only face excluding some point's sphere (the guarantee below is per face).
//  The MVIE of iteration k + 1 starts from the one of k, shrunk to fit.
//
// Guarantees (kOk, kMvieNotConverged): every obstacle point's sphere of radius delta is outside
// one face, so every q in the polytope has ||q - o|| >= delta for every point o; the polytope
// contains s_a and s_b_used (both >= the effective seed margin inside the CIRI faces).
//
// Seed handling: s_a closer than delta to a point -> kSeedInObstacle. If only the segment toward
// s_b runs into an inflated point, s_b is pulled back along the segment to the last safe point
// (result.seed_b_used, result.seed_b_clipped = true): the polytope contains {s_a, seed_b_used}.
//
// Safe outputs: kInvalidInput (NaN/inf seeds, points or params, empty/invalid bounds, a seed
// outside bounds, more than cap::kMaxObstaclePoints points) and kSeedInObstacle return the
// zero-size box {seed_a} (six faces; the only motion it allows is to hold position) or, when
// seed_a itself is not finite, an empty polytope (two contradictory faces), with
// ellipsoid = {seed_a (or 0), 1e-9 I}.
// kFaceCapacity: more separating faces than fit (cap::kMaxCiriCandidateFaces while building, or
// cap::kMaxPolytopeFaces after redundancy removal). The faces of the nearest points (earliest
// in the metric order) are kept; result.points_unseparated counts the points whose sphere the
// output polytope does NOT exclude: the polytope is collision-free only when that count is 0.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/ellipsoid.hpp"
#include "irbl/geometry/halfspace.hpp"
#include "irbl/geometry/mvie.hpp"
#include "irbl/geometry/polytope.hpp"
#include "irbl/geometry/types.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::geom {

/// CIRI's first ellipsoid (the metric of the first separation).
enum class CiriStart : std::uint8_t {
  kNeedle,    ///< thin: half-axes |ab|/2 + initial_radius along the segment, initial_radius across
  kLineSeed,  ///< line-seed inflation: grown about the segment until it touches the inflated points
};

struct CiriParams {
  double robot_radius = 0.2;          ///< delta_i: obstacle points are spheres of this radius [m]
  std::size_t max_iterations = 4;     ///< outer iterations (separation + MVIE), <= cap::kMaxCiriIterations
  double min_volume_gain = 0.01;      ///< stop when vol(E_k+1)/vol(E_k) - 1 is below this
  double seed_margin = 1e-3;          ///< seeds stay this far inside every CIRI face [m]
  /// First ellipsoid. kNeedle stays the default: kLineSeed's polytopes are 2-4x larger at the same
  /// iterations, but each call costs 1.3-1.5x the needle's (docs/design-choices.md).
  CiriStart start = CiriStart::kNeedle;
  double initial_radius = 0.05;       ///< kNeedle: minor half-axis of the first ellipsoid [m]
  /// MVIE inside CIRI: log-volume gap 0.5 %, mu 30; from the previous ellipsoid (bounded by the
  /// bounds, so no Chebyshev LP), joining the path at gap 0.1.
  MvieParams mvie{5e-3, 30.0, 120, 0.1, true, 0.5};
};

enum class CiriStatus : std::uint8_t { kOk, kInvalidInput, kSeedInObstacle, kMvieNotConverged, kFaceCapacity };

constexpr const char* to_string(CiriStatus s) {
  switch (s) {
    case CiriStatus::kOk: return "ok";
    case CiriStatus::kInvalidInput: return "invalid_input";
    case CiriStatus::kSeedInObstacle: return "seed_in_obstacle";
    case CiriStatus::kMvieNotConverged: return "mvie_not_converged";
    case CiriStatus::kFaceCapacity: return "face_capacity";
  }
  return "unknown";
}

struct CiriResult {
  Polytope polytope;
  Ellipsoid ellipsoid;
  std::uint32_t iterations = 0;   ///< outer iterations run
  std::uint32_t points_used = 0;  ///< input points whose sphere can reach the bounds (the rest are cut by bounds)
  CiriStatus status = CiriStatus::kOk;
  // --- additions beyond the base API ---
  std::uint32_t points_unseparated = 0;  ///< points whose sphere the output does not exclude (0 unless kFaceCapacity)
  std::uint32_t ciri_faces = 0;          ///< faces of the output that came from obstacle points
  Vec3 seed_b_used = Vec3::Zero();       ///< s_b, or the point it was pulled back to
  bool seed_b_clipped = false;
  MvieStatus last_mvie = MvieStatus::kOk;
};

/// What Ciri::separate_far did with the points beyond the inflation's.
struct FarSeparation {
  std::uint32_t checked = 0;      ///< far points given
  std::uint32_t separated = 0;    ///< far points the polytope did not exclude that got a new face
  std::uint32_t faces_added = 0;  ///< faces appended to the polytope
  std::uint32_t left = 0;         ///< far points whose sphere the output still does not exclude
};

class Ciri {  // owns its fixed workspace; construct once at init (~170 kB: heap-allocate it at init)
 public:
  [[nodiscard]] CiriStatus inflate(const Vec3& seed_a, const Vec3& seed_b, std::span<const Vec3> points,
                                   const Polytope& bounds, const CiriParams& params, CiriResult& out);

  /// Bounded-point CIRI's second stage: `far` are obstacle points farther from seed_a than every
  /// point given to inflate() (which produced `out`). Those whose sphere no face of out.polytope
  /// excludes get step (a)'s separating half-space from out.ellipsoid, with the same seed rule, and
  /// the half-spaces are appended to out.polytope (no second MVIE: the polytope only shrinks, the
  /// seeds stay inside). Points too near the seed segment for that rule, or beyond the face
  /// capacities, are left: FarSeparation::left counts them, and the caller must keep B away from
  /// them (the cell shrinks S). Does nothing unless `out` is a kOk / kMvieNotConverged /
  /// kFaceCapacity result of inflate() with the same seed_a and params.
  FarSeparation separate_far(const Vec3& seed_a, std::span<const Vec3> far, const CiriParams& params, CiriResult& out);

 private:
  using FaceList = StaticVector<HalfSpace, cap::kMaxCiriCandidateFaces>;

  /// (a): separating half-spaces for ellipsoid e into faces_ (after the bounds). Returns the
  /// number of points left unseparated because faces_ filled up.
  std::size_t separate(const Ellipsoid& e, const Vec3& sa, const Vec3& sb, double delta, double margin);
  /// Redundancy removal of best_faces_ by facets: face i stays when its plane cut by every other
  /// face leaves a polygon of positive area. False (nothing changed) when the square the polygons
  /// are cut from, about `inside` and sized by the bounds, may not have covered the set.
  bool compact_by_facets(const Vec3& inside, const Polytope& bounds);
  /// After redundancy removal of best_faces_ (faces_ = the candidates before it): appends the
  /// removed faces that are the only ones excluding some point's sphere. Returns the points no
  /// candidate excludes.
  std::size_t restore_excluders(double delta);
  /// CiriStart::kLineSeed's ellipsoid about {sa, sb} for the loaded points (uses the scratch).
  Ellipsoid line_seed_ellipsoid(const Vec3& sa, const Vec3& sb, const Polytope& bounds, double delta);
  /// Points whose sphere no face of `faces` excludes.
  std::size_t count_unseparated(std::span<const HalfSpace> faces, double delta) const;

  // Relevant points (structure of arrays) and per-iteration scratch.
  std::array<double, cap::kMaxObstaclePoints> px_{};
  std::array<double, cap::kMaxObstaclePoints> py_{};
  std::array<double, cap::kMaxObstaclePoints> pz_{};
  std::array<double, cap::kMaxObstaclePoints> wx_{};  // alive points of the current separation
  std::array<double, cap::kMaxObstaclePoints> wy_{};
  std::array<double, cap::kMaxObstaclePoints> wz_{};
  std::array<double, cap::kMaxObstaclePoints> key_{};
  std::array<double, cap::kMaxObstaclePoints> tmp_{};  // per-point values of one pass
  std::size_t n_points_ = 0;
  std::size_t n_bounds_ = 0;
  FaceList faces_;
  FaceList best_faces_;
  std::array<bool, cap::kMaxCiriCandidateFaces> facet_kept_{};
  std::array<Vec3, cap::kMaxCiriCandidateFaces + 4> poly_a_{};  // facet polygons being cut
  std::array<Vec3, cap::kMaxCiriCandidateFaces + 4> poly_b_{};
};

}  // namespace irbl::geom
