// MVIE by log-barrier Newton on (c, L); see mvie.hpp for the formulation.
//
// Unknowns x = [c_0 c_1 c_2 | L_00 L_10 L_20 L_11 L_21 L_22] (9). For face (n, d):
//   v = L^T n (v_k = sum_{j>=k} L_jk n_j),  slack s = d - n . c - ||v||,
//   ds/dc = -n,  ds/dL_jk = -u_k n_j (u = v/||v||),  d2||v||/dL_jk dL_j'k' = n_j n_j' P_kk' / ||v||
// with P = I - u u^T, so -log s has the PSD Hessian g g^T / s^2 + J^T P J / (||v|| s).
#include "irbl/geometry/mvie.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/seidel_lp.hpp"

namespace irbl::geom {
namespace {

// Plain arrays, not Eigen, in the Newton loop: fast in Debug + sanitizer builds as well.
using Vec9 = std::array<double, 9>;
using Mat9 = std::array<std::array<double, 9>, 9>;  // lower triangle used

// (row, col) of L for the entries x[3 + a], a = 0..5.
constexpr std::array<std::size_t, 6> kRow = {0, 1, 2, 1, 2, 2};
constexpr std::array<std::size_t, 6> kCol = {0, 0, 0, 1, 1, 2};
constexpr std::array<std::size_t, 3> kDiag = {3, 6, 8};  // x index of L_00, L_11, L_22

Mat3 unpack_l(const Vec9& x) {
  Mat3 l = Mat3::Zero();
  for (std::size_t a = 0; a < 6; ++a) l(static_cast<int>(kRow[a]), static_cast<int>(kCol[a])) = x[3 + a];
  return l;
}

Vec9 pack(const Vec3& c, const Mat3& l) {
  Vec9 x{};
  for (int k = 0; k < 3; ++k) x[static_cast<std::size_t>(k)] = c[k];
  for (std::size_t a = 0; a < 6; ++a) x[3 + a] = l(static_cast<int>(kRow[a]), static_cast<int>(kCol[a]));
  return x;
}


// sum log of positive values, with one log per 16 factors (log dominates the cost otherwise);
// the slacks of a metre-scale polytope are far from under/overflow in groups of 16.
struct LogSum {
  double acc = 0.0;
  double prod = 1.0;
  int count = 0;
  void add(double v) {
    prod *= v;
    if (++count == 16) flush();
  }
  void flush() {
    acc += std::log(prod);
    prod = 1.0;
    count = 0;
  }
  double total() {
    flush();
    return acc;
  }
};

// The barrier's two parts at x: log det L and sum log s_i (false outside the domain). The barrier
// at weight t is -t logdet - sumlog: one evaluation serves every t.
struct BarrierParts {
  double logdet = 0.0;
  double sumlog = 0.0;
  [[nodiscard]] double at(double t) const { return -t * logdet - sumlog; }
};

bool barrier_parts(const Vec9& x, std::span<const HalfSpace> faces, BarrierParts& out) {
  if (!(x[3] > 0.0) || !(x[6] > 0.0) || !(x[8] > 0.0)) return false;
  LogSum logs;
  for (const HalfSpace& h : faces) {
    const double n0 = h.n[0], n1 = h.n[1], n2 = h.n[2];
    const double v0 = x[3] * n0 + x[4] * n1 + x[5] * n2;
    const double v1 = x[6] * n1 + x[7] * n2;
    const double v2 = x[8] * n2;
    const double s = h.d - n0 * x[0] - n1 * x[1] - n2 * x[2] - std::sqrt(v0 * v0 + v1 * v1 + v2 * v2);
    if (!(s > 0.0)) return false;
    logs.add(s);
  }
  out.logdet = std::log(x[3] * x[6] * x[8]);
  out.sumlog = logs.total();
  return true;
}

// Gradient and Hessian of the barrier (lower triangle), plain arrays. Per face, with
// un_a = u_k n_j for L entry a = (j, k), w = 1/s^2, f = 1/(|v| s):
//   c-c: w n n^T;  c-L: w n un^T;  L-L: n_j n_j' (f delta_kk' + (w - f) u_k u_k')
// (g g^T / s^2 + J^T P J / (|v| s) with P = I - u u^T, grouped so each entry is one product).
void gradient_hessian(const Vec9& x, std::span<const HalfSpace> faces, double t, Vec9& gg, Mat9& hh) {
  gg.fill(0.0);
  for (auto& row : hh) row.fill(0.0);
  for (const HalfSpace& h : faces) {
    const double n0 = h.n[0], n1 = h.n[1], n2 = h.n[2];
    const double v0 = x[3] * n0 + x[4] * n1 + x[5] * n2;
    const double v1 = x[6] * n1 + x[7] * n2;
    const double v2 = x[8] * n2;
    const double vn = std::sqrt(v0 * v0 + v1 * v1 + v2 * v2);
    const double inv_s = 1.0 / (h.d - n0 * x[0] - n1 * x[1] - n2 * x[2] - vn);
    const double inv_vn = 1.0 / vn;
    const double u0 = v0 * inv_vn, u1 = v1 * inv_vn, u2 = v2 * inv_vn;
    const double w = inv_s * inv_s;
    const double f = inv_s * inv_vn;
    const double n[3] = {n0, n1, n2};
    // L entries a = (row, col): (0,0) (1,0) (2,0) (1,1) (2,1) (2,2).
    const double un[6] = {u0 * n0, u0 * n1, u0 * n2, u1 * n1, u1 * n2, u2 * n2};
    // M = f I + (w - f) u u^T (lower), and n n^T (lower).
    const double e = w - f;
    const double m[3][3] = {{f + e * u0 * u0, 0.0, 0.0}, {e * u1 * u0, f + e * u1 * u1, 0.0},
                            {e * u2 * u0, e * u2 * u1, f + e * u2 * u2}};
    const double nn[3][3] = {{n0 * n0, 0.0, 0.0}, {n1 * n0, n1 * n1, 0.0}, {n2 * n0, n2 * n1, n2 * n2}};
    for (std::size_t i = 0; i < 3; ++i) {
      gg[i] += n[i] * inv_s;
      const double wn = w * n[i];
      for (std::size_t j = 0; j <= i; ++j) hh[i][j] += wn * n[j];
    }
    for (std::size_t a = 0; a < 6; ++a) {
      gg[3 + a] += un[a] * inv_s;
      const double wu = w * un[a];
      for (std::size_t j = 0; j < 3; ++j) hh[3 + a][j] += wu * n[j];
      const std::size_t ra = kRow[a], ca = kCol[a];
      for (std::size_t b2 = 0; b2 <= a; ++b2) {
        const std::size_t rb = kRow[b2], cb = kCol[b2];
        const double nab = ra >= rb ? nn[ra][rb] : nn[rb][ra];
        const double mab = ca >= cb ? m[ca][cb] : m[cb][ca];
        hh[3 + a][3 + b2] += nab * mab;
      }
    }
  }
  for (const std::size_t k : kDiag) {
    gg[k] -= t / x[k];
    hh[k][k] += t / (x[k] * x[k]);
  }
}

// In-place Cholesky of the lower triangle of h (9x9); inv_diag = 1 / the factor's diagonal (one
// division per column: divisions in the inner loops are a latency chain). False when not PD.
bool cholesky_factor(Mat9& h, Vec9& inv_diag) {
  for (std::size_t j = 0; j < 9; ++j) {
    double d = h[j][j];
    for (std::size_t k = 0; k < j; ++k) d -= h[j][k] * h[j][k];
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    const double inv = 1.0 / ljj;
    h[j][j] = ljj;
    inv_diag[j] = inv;
    for (std::size_t i = j + 1; i < 9; ++i) {
      double v = h[i][j];
      for (std::size_t k = 0; k < j; ++k) v -= h[i][k] * h[j][k];
      h[i][j] = v * inv;
    }
  }
  return true;
}

// Solve (l l^T) dx = rhs with the factor of cholesky_factor.
void cholesky_apply(const Mat9& l, const Vec9& inv_diag, const Vec9& rhs, Vec9& dx) {
  Vec9 y{};
  for (std::size_t i = 0; i < 9; ++i) {
    double v = rhs[i];
    for (std::size_t k = 0; k < i; ++k) v -= l[i][k] * y[k];
    y[i] = v * inv_diag[i];
  }
  for (std::size_t ii = 9; ii-- > 0;) {
    double v = y[ii];
    for (std::size_t k = ii + 1; k < 9; ++k) v -= l[k][ii] * dx[k];
    dx[ii] = v * inv_diag[ii];
  }
}

// In-place Cholesky of the lower triangle of h (9x9) and solve h dx = rhs. False when not PD.
bool cholesky_solve(Mat9& h, Vec9& inv_diag, const Vec9& rhs, Vec9& dx) {
  if (!cholesky_factor(h, inv_diag)) return false;
  cholesky_apply(h, inv_diag, rhs, dx);
  return true;
}

bool valid_faces(std::span<const HalfSpace> faces) {
  if (faces.empty() || faces.size() > cap::kMaxLpConstraints) return false;
  for (const HalfSpace& h : faces) {
    if (!h.n.allFinite() || !std::isfinite(h.d) || !(h.n.squaredNorm() > 1e-24)) return false;
  }
  return true;
}

}  // namespace

double ellipsoid_max_violation(std::span<const HalfSpace> faces, const Ellipsoid& e) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const HalfSpace& h : faces) {
    const double v = (e.L.transpose() * h.n).norm() + h.n.dot(e.c) - h.d;
    if (v > worst) worst = v;
  }
  return worst;
}

MvieStatus mvie(std::span<const HalfSpace> faces, Ellipsoid& out, const MvieParams& params,
                const Ellipsoid* warm_start, MvieInfo* info) {
  if (!valid_faces(faces)) return MvieStatus::kInvalidInput;
  if (!(params.gap > 0.0) || !(params.mu > 1.0)) return MvieStatus::kInvalidInput;
  if (info != nullptr) *info = MvieInfo{};
  // Warm start: shrunk about its centre until 3 % inside every face (the previous polytope's MVIE
  // crosses some of the new faces; its centre usually stays well inside).
  Ellipsoid w;
  double scale = 0.0;
  if (warm_start != nullptr && warm_start->c.allFinite() && warm_start->L.allFinite()) {
    w = *warm_start;
    w.L = w.L.triangularView<Eigen::Lower>();
    scale = 1.0;
    for (const HalfSpace& h : faces) {
      const double room = h.d - h.n.dot(w.c);
      const double reach = (w.L.transpose() * h.n).norm();
      scale = room > 0.0 ? std::min(scale, room / std::max(reach, 1e-300)) : 0.0;
    }
    w.L *= 0.97 * scale;
    if (!((w.L.diagonal().array() > 0.0).all()) || !(ellipsoid_max_violation(faces, w) < 0.0)) scale = 0.0;
  }
  Vec9 x{};
  bool warm = false;
  if (params.trust_warm_start && scale >= params.trust_warm_scale) {
    // The caller vouches for a bounded polytope: no Chebyshev LP.
    x = pack(w.c, w.L);
    warm = true;
  } else {
    Vec3 center = Vec3::Zero();
    double radius = 0.0;
    const LpStatus lp = chebyshev_center(faces, center, radius);
    if (lp == LpStatus::kInfeasible) return MvieStatus::kInfeasible;
    if (lp != LpStatus::kOptimal) return MvieStatus::kInvalidInput;
    if (info != nullptr) info->chebyshev_radius = radius;
    // Start: the Chebyshev ball shrunk by 10 % (slack >= 0.1 r on every face), or the Dikin
    // ellipsoid of the face barrier at its centre, {x : (x - c)^T H (x - c) <= 1} with
    // H = sum n n^T / s^2 (inside every face), shrunk alike when larger: it has the polytope's
    // shape, so the first centring starts closer. The warm start when larger still.
    x = pack(center, Mat3::Identity() * (0.9 * radius));
    double start_det = std::pow(0.9 * radius, 3);
    {
      Mat3 h = Mat3::Zero();
      for (const HalfSpace& f : faces) {
        const double sl = f.d - f.n.dot(center);
        h += f.n * f.n.transpose() / (sl * sl);
      }
      const Eigen::LLT<Mat3> hl(h);
      if (hl.info() == Eigen::Success) {
        // E = {c + L u}: L L^T = H^-1, so L = chol(H^-1).
        const Eigen::LLT<Mat3> ql(hl.solve(Mat3::Identity()));
        if (ql.info() == Eigen::Success) {
          const Mat3 l = 0.9 * Mat3(ql.matrixL());
          const double det = l.diagonal().prod();
          if (det > start_det && (l.diagonal().array() > 0.0).all()) {
            x = pack(center, l);
            start_det = det;
          }
        }
      }
    }
    if (scale > 0.0 && w.L.diagonal().prod() > start_det) {
      x = pack(w.c, w.L);
      warm = true;
    }
  }

  const double m = static_cast<double>(faces.size());
  // Initial barrier weight: duality gap 1 in log det L from the ball; from an accepted warm start
  // (already near the optimum) the path is joined further along, at gap warm_gap.
  double t = warm ? m / std::max(params.warm_gap, params.gap) : m;
  const double t_final = m / params.gap;
  std::size_t steps = 0;
  std::uint32_t outer = 0;
  bool converged = false;
  Vec9 g{};
  Mat9 hess{};
  Vec9 inv_diag{};
  bool have_factor = false;  // hess holds the Cholesky factor of the Hessian at x
  BarrierParts px;           // at x (strictly inside: the start is)
  if (!barrier_parts(x, faces, px)) return MvieStatus::kInfeasible;
  while (steps < params.max_newton_steps) {
    // Centre for this t.
    bool centred = false;
    have_factor = false;
    double fx = px.at(t);
    while (steps < params.max_newton_steps) {
      gradient_hessian(x, faces, t, g, hess);
      Vec9 dx{};
      if (!cholesky_solve(hess, inv_diag, g, dx)) break;
      have_factor = true;
      double decrement2 = 0.0;
      for (std::size_t k = 0; k < 9; ++k) {
        dx[k] = -dx[k];
        decrement2 -= g[k] * dx[k];
      }
      ++steps;
      if (!(decrement2 >= 0.0) || !std::isfinite(decrement2)) break;
      // Intermediate centring can be loose (Newton decrement below 1: near enough the path for
      // the predictor); the last is tight (its suboptimality 1e-4 / t is far below the gap).
      if (decrement2 * 0.5 < (t >= t_final ? 1e-4 : 0.5)) {
        centred = true;
        break;
      }
      double alpha = 1.0;
      bool moved = false;
      for (int ls = 0; ls < 40; ++ls) {
        Vec9 xn;
        for (std::size_t k = 0; k < 9; ++k) xn[k] = x[k] + alpha * dx[k];
        BarrierParts pn;
        const double fn = barrier_parts(xn, faces, pn) ? pn.at(t) : std::numeric_limits<double>::infinity();
        if (fn <= fx - 0.25 * alpha * decrement2) {
          x = xn;
          px = pn;
          fx = fn;
          moved = true;
          break;
        }
        alpha *= 0.5;
      }
      if (!moved) {  // no progress possible at this t: numerically centred
        centred = true;
        break;
      }
    }
    ++outer;
    if (!centred) break;
    if (t >= t_final) {
      converged = true;
      break;
    }
    const double t_next = std::min(t * params.mu, t_final);
    // Predictor along the central path's tangent, H dx/dt = -grad f0 (H of the barrier at t,
    // factored by the last Newton step; f0 = -sum log L_jj). The path is near x* + a / t, so
    // t -> t_next moves x by (1 - t / t_next) t dx/dt; three times that, halved until it lowers
    // the barrier at t_next, measured fewest Newton steps after it (BM_Mvie's polytopes).
    if (have_factor) {
      Vec9 rhs{};
      for (const std::size_t k : kDiag) rhs[k] = 3.0 * t * (1.0 - t / t_next) / x[k];
      Vec9 dx{};
      cholesky_apply(hess, inv_diag, rhs, dx);
      const double f_here = px.at(t_next);
      double alpha = 1.0;
      for (int ls = 0; ls < 6; ++ls) {
        Vec9 xn;
        for (std::size_t k = 0; k < 9; ++k) xn[k] = x[k] + alpha * dx[k];
        BarrierParts pn;
        if (barrier_parts(xn, faces, pn) && pn.at(t_next) < f_here) {
          x = xn;
          px = pn;
          break;
        }
        alpha *= 0.5;
      }
    }
    t = t_next;
  }

  out.c = Vec3(x[0], x[1], x[2]);
  out.L = unpack_l(x);
  if (info != nullptr) {
    info->newton_steps = static_cast<std::uint32_t>(steps);
    info->outer_steps = outer;
  }
  return converged ? MvieStatus::kOk : MvieStatus::kNotConverged;
}

}  // namespace irbl::geom
