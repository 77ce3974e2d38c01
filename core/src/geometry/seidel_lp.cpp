// Seidel's randomised incremental LP (R. Seidel, "Small-dimensional linear programming and convex
// hulls made easy", 1991), iterative form, fixed dimension D <= 4, fixed workspace.
//
// Level D keeps the current optimum y of the constraints seen so far, starting from the vertex of
// its own axis box |y_k| <= M that minimises c . y. When constraint i is violated, the optimum of
// the first i+1 constraints lies on its boundary plane (convexity: the segment from the old
// optimum to any new optimum crosses that plane at a point no worse), so level D-1 solves the LP
// of constraints 0..i-1 projected on that plane, in orthonormal plane coordinates z (y = y0 + B z).
// The parent's box is passed down as 2D ordinary constraints (after the others), so the child's
// own axis box (half-size 2 M sqrt(D), which contains box ∩ plane) only supplies its trivial
// starting vertex.
#include "irbl/geometry/seidel_lp.hpp"

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace irbl::geom {
namespace {

// Plain arrays, not Eigen, in the inner loops: these run thousands of times per CIRI call and
// must stay fast in unoptimised (Debug + sanitizer) test builds too.
template <std::size_t D>
struct Cons {
  double a[D];
  double b;
};

template <std::size_t D>
double dot(const double* a, const double* y) {
  double s = 0.0;
  for (std::size_t k = 0; k < D; ++k) s += a[k] * y[k];
  return s;
}

// Constraints one level may hold: the caller's + 2D box faces per level above it.
constexpr std::size_t kLevelCapacity = cap::kMaxLpConstraints + 32;

struct Workspace {
  std::array<Cons<3>, kLevelCapacity> l3;
  std::array<Cons<2>, kLevelCapacity> l2;
  std::array<Cons<1>, kLevelCapacity> l1;
  std::array<std::uint16_t, cap::kMaxLpConstraints> order;

  template <std::size_t D>
  Cons<D>* level() {
    if constexpr (D == 3) return l3.data();
    if constexpr (D == 2) return l2.data();
    if constexpr (D == 1) return l1.data();
    return nullptr;
  }
};

constexpr double kParallel = 1e-12;  // |projected normal| below this: parallel to the plane

// Base case: an interval.
LpStatus seidel1(double c, const Cons<1>* cs, std::size_t n, double box, double& y) {
  double lo = -box;
  double hi = box;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = cs[i].a[0];
    const double b = cs[i].b;
    if (a > kParallel) {
      const double v = b / a;
      if (v < hi) hi = v;
    } else if (a < -kParallel) {
      const double v = b / a;
      if (v > lo) lo = v;
    } else if (b < -kLpTolerance) {
      return LpStatus::kInfeasible;
    }
  }
  if (lo > hi + kLpTolerance) return LpStatus::kInfeasible;
  if (lo > hi) lo = hi;  // within tolerance: a single point
  y = c > 0.0 ? lo : hi;
  return LpStatus::kOptimal;
}

// Orthonormal basis of the plane orthogonal to the unit vector u: columns 1..D-1 of the
// Householder reflector H = I - 2 w w^T / |w|^2, w = u + sign(u_0) e_0, which maps u to -+e_0.
// basis[r][k] = H(r, k + 1).
template <std::size_t D>
void plane_basis(const double* u, double (&basis)[D][D - 1]) {
  double w[D];
  for (std::size_t k = 0; k < D; ++k) w[k] = u[k];
  w[0] += u[0] >= 0.0 ? 1.0 : -1.0;
  const double s = 2.0 / dot<D>(w, w);  // |w|^2 = 2 (1 + |u_0|) >= 2
  for (std::size_t r = 0; r < D; ++r)
    for (std::size_t k = 1; k < D; ++k) basis[r][k - 1] = (r == k ? 1.0 : 0.0) - s * w[r] * w[k];
}

template <std::size_t D>
LpStatus seidel(const double* c, const Cons<D>* cs, std::size_t n, double box, double* y, Workspace& ws) {
  if constexpr (D == 1) {
    (void)ws;
    return seidel1(c[0], cs, n, box, y[0]);
  } else {
    for (std::size_t k = 0; k < D; ++k) y[k] = c[k] > 0.0 ? -box : box;
    Cons<D - 1>* sub = ws.template level<D - 1>();
    for (std::size_t i = 0; i < n; ++i) {
      const double* a = cs[i].a;
      const double b = cs[i].b;
      if (dot<D>(a, y) <= b + kLpTolerance) continue;
      const double an = std::sqrt(dot<D>(a, a));
      if (an < kParallel) return LpStatus::kInfeasible;  // 0 . y <= b < 0
      double u[D];
      double y0[D];  // closest point of the plane to the origin
      for (std::size_t k = 0; k < D; ++k) {
        u[k] = a[k] / an;
        y0[k] = u[k] * (b / an);
      }
      double basis[D][D - 1];
      plane_basis<D>(u, basis);
      std::size_t m = 0;
      for (std::size_t j = 0; j < i; ++j) {
        Cons<D - 1>& t = sub[m++];
        for (std::size_t k = 0; k < D - 1; ++k) {
          double v = 0.0;
          for (std::size_t r = 0; r < D; ++r) v += basis[r][k] * cs[j].a[r];
          t.a[k] = v;
        }
        t.b = cs[j].b - dot<D>(cs[j].a, y0);
      }
      // This level's box last: for bounded problems it is rarely violated, so it costs one
      // check each instead of a recursion from the far box corner.
      for (std::size_t r = 0; r < D; ++r) {
        Cons<D - 1>& up = sub[m++];
        Cons<D - 1>& down = sub[m++];
        for (std::size_t k = 0; k < D - 1; ++k) {
          up.a[k] = basis[r][k];
          down.a[k] = -basis[r][k];
        }
        up.b = box - y0[r];
        down.b = box + y0[r];
      }
      double csub[D - 1];
      for (std::size_t k = 0; k < D - 1; ++k) {
        double v = 0.0;
        for (std::size_t r = 0; r < D; ++r) v += basis[r][k] * c[r];
        csub[k] = v;
      }
      double z[D - 1] = {};
      const double child_box = 2.0 * box * std::sqrt(static_cast<double>(D));
      const LpStatus s = seidel<D - 1>(csub, sub, m, child_box, z, ws);
      if (s != LpStatus::kOptimal) return LpStatus::kInfeasible;
      for (std::size_t r = 0; r < D; ++r) {
        double v = y0[r];
        for (std::size_t k = 0; k < D - 1; ++k) v += basis[r][k] * z[k];
        y[r] = v;
      }
    }
    return LpStatus::kOptimal;
  }
}

void shuffle(std::uint16_t* order, std::size_t n, std::uint64_t seed) {
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint16_t>(i);
  XorShift64 rng(seed);
  for (std::size_t i = n; i > 1; --i) {
    const std::size_t j = rng.below(i);
    const std::uint16_t t = order[i - 1];
    order[i - 1] = order[j];
    order[j] = t;
  }
}

template <std::size_t D>
bool on_box(const double* y) {
  for (std::size_t k = 0; k < D; ++k) {
    if (std::abs(y[k]) >= kLpBox * (1.0 - 1e-9)) return true;
  }
  return false;
}

// Top level: shuffled, validated copy of the constraints (get(i, a, b) fills row i).
template <std::size_t D, typename Get>
LpStatus solve_top(const double* c, std::size_t n, Get get, double* y, std::uint64_t seed) {
  if (n > cap::kMaxLpConstraints) return LpStatus::kInvalidInput;
  for (std::size_t k = 0; k < D; ++k) {
    if (!std::isfinite(c[k])) return LpStatus::kInvalidInput;
  }
  Workspace ws;
  shuffle(ws.order.data(), n, seed);
  std::array<Cons<D>, cap::kMaxLpConstraints> input;
  for (std::size_t i = 0; i < n; ++i) {
    Cons<D>& k = input[i];
    if (!get(ws.order[i], k.a, k.b)) return LpStatus::kInvalidInput;
    double nn = 0.0;
    for (std::size_t q = 0; q < D; ++q) {
      if (!std::isfinite(k.a[q])) return LpStatus::kInvalidInput;
      nn += k.a[q] * k.a[q];
    }
    if (!std::isfinite(k.b) || !(nn > 0.0)) return LpStatus::kInvalidInput;
  }
  double sol[D] = {};
  const LpStatus s = seidel<D>(c, input.data(), n, kLpBox, sol, ws);
  if (s != LpStatus::kOptimal) return s;
  for (std::size_t k = 0; k < D; ++k) y[k] = sol[k];
  return on_box<D>(sol) ? LpStatus::kUnbounded : LpStatus::kOptimal;
}

}  // namespace

LpStatus solve_lp3(const Vec3& c, std::span<const HalfSpace> hs, Vec3& x, std::uint64_t seed) {
  auto get = [&](std::size_t i, double* a, double& b) {
    for (int k = 0; k < 3; ++k) a[static_cast<std::size_t>(k)] = hs[i].n[k];
    b = hs[i].d;
    return true;
  };
  const double cc[3] = {c[0], c[1], c[2]};
  double y[3] = {};
  const LpStatus s = solve_top<3>(cc, hs.size(), get, y, seed);
  if (s == LpStatus::kOptimal || s == LpStatus::kUnbounded) x = Vec3(y[0], y[1], y[2]);
  return s;
}

LpStatus solve_lp4(const Vec4& c, std::span<const HalfSpace4> hs, Vec4& out, std::uint64_t seed) {
  auto get = [&](std::size_t i, double* a, double& b) {
    for (int k = 0; k < 4; ++k) a[static_cast<std::size_t>(k)] = hs[i].a[k];
    b = hs[i].b;
    return true;
  };
  const double cc[4] = {c[0], c[1], c[2], c[3]};
  double y[4] = {};
  const LpStatus s = solve_top<4>(cc, hs.size(), get, y, seed);
  if (s == LpStatus::kOptimal || s == LpStatus::kUnbounded) out = Vec4(y[0], y[1], y[2], y[3]);
  return s;
}

LpStatus chebyshev_center(std::span<const HalfSpace> hs, Vec3& center, double& radius, std::uint64_t seed) {
  // Variables (x, r): min -r s.t. n_i . x + ||n_i|| r <= d_i.
  auto get = [&](std::size_t i, double* a, double& b) {
    for (int k = 0; k < 3; ++k) a[static_cast<std::size_t>(k)] = hs[i].n[k];
    a[3] = hs[i].n.norm();
    b = hs[i].d;
    return a[3] > 0.0;
  };
  const double c[4] = {0.0, 0.0, 0.0, -1.0};
  double y[4] = {};
  const LpStatus s = solve_top<4>(c, hs.size(), get, y, seed);
  if (s == LpStatus::kInvalidInput || s == LpStatus::kInfeasible) return s;
  center = Vec3(y[0], y[1], y[2]);
  radius = y[3];
  if (s == LpStatus::kUnbounded) return s;
  return radius > kLpTolerance ? LpStatus::kOptimal : LpStatus::kInfeasible;
}

LpStatus chebyshev_center(const Polytope& p, Vec3& center, double& radius) {
  return chebyshev_center(p.faces().span(), center, radius, kLpDefaultSeed);
}

RedundancyStatus compact_nonredundant_faces(std::span<HalfSpace> faces, std::size_t& kept, double tol,
                                            const Ellipsoid* inscribed) {
  const std::size_t n = faces.size();
  kept = n;
  if (n > cap::kMaxLpConstraints) return RedundancyStatus::kInvalidInput;
  for (const HalfSpace& h : faces) {
    if (!h.n.allFinite() || !std::isfinite(h.d) || !(h.n.squaredNorm() > 0.0)) return RedundancyStatus::kInvalidInput;
  }
  std::array<bool, cap::kMaxLpConstraints> alive{};
  for (std::size_t i = 0; i < n; ++i) alive[i] = true;
  // Cheap certificate first: from a deep interior point c, the foot of the perpendicular on face
  // i, c + slack_i n_i, lies strictly inside every other face -> face i bounds the set. Only the
  // faces this cannot certify need an LP. (c from one 4D LP; skipped when it fails.)
  // With an inscribed ellipsoid E = {c + L u} the point is where the plane of face i touches the
  // scaled copy of E, c + (d_i - n_i . c) Q n_i / (n_i^T Q n_i) with Q = L L^T (any point of the
  // plane strictly inside the other faces certifies face i).
  std::array<bool, cap::kMaxLpConstraints> certified{};
  Vec3 c = Vec3::Zero();
  double radius = 0.0;
  Mat3 q = Mat3::Identity();
  LpStatus cs = LpStatus::kOptimal;
  if (inscribed != nullptr && inscribed->c.allFinite() && inscribed->L.allFinite()) {
    c = inscribed->c;
    const Mat3 l = inscribed->L.triangularView<Eigen::Lower>();
    q = l * l.transpose();
  } else {
    cs = chebyshev_center(std::span<const HalfSpace>(faces.data(), n), c, radius, kLpDefaultSeed);
  }
  if (cs == LpStatus::kOptimal) {
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 qn = q * faces[i].n;
      const double nqn = faces[i].n.dot(qn);
      if (!(nqn > 0.0)) continue;
      const Vec3 foot = c + qn * ((faces[i].d - faces[i].n.dot(c)) / nqn);
      bool inside = true;
      for (std::size_t j = 0; j < n && inside; ++j) {
        if (j == i) continue;
        inside = faces[j].n.dot(foot) < faces[j].d - 1e-9 * faces[j].n.norm();
      }
      certified[i] = inside;
    }
  }
  std::array<HalfSpace, cap::kMaxLpConstraints> others;
  for (std::size_t i = 0; i < n; ++i) {
    if (certified[i]) continue;
    std::size_t m = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && alive[j]) others[m++] = faces[j];
    }
    // Cap the objective just beyond the face so the LP is bounded in its direction.
    HalfSpace cap_face = faces[i];
    cap_face.d += 1.0;
    others[m++] = cap_face;
    Vec3 x = Vec3::Zero();
    const LpStatus s = solve_lp3(-faces[i].n, std::span<const HalfSpace>(others.data(), m), x,
                                 kLpDefaultSeed + i);
    if (s == LpStatus::kInfeasible) return RedundancyStatus::kEmpty;
    if (s == LpStatus::kInvalidInput) return RedundancyStatus::kInvalidInput;
    if (faces[i].n.dot(x) <= faces[i].d + tol * faces[i].n.norm()) alive[i] = false;
  }
  std::size_t w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (alive[i]) faces[w++] = faces[i];
  }
  kept = w;
  return RedundancyStatus::kOk;
}

}  // namespace irbl::geom
