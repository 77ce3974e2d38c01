// CIRI (Ren et al. 2025) over bounded obstacle points; see ciri_polytope.hpp for the algorithm,
// the guarantees and the safe outputs.
#include "irbl/geometry/ciri_polytope.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "irbl/geometry/seidel_lp.hpp"

namespace irbl::geom {
namespace {

static_assert(cap::kMaxCiriCandidateFaces <= cap::kMaxLpConstraints, "CIRI faces go through the LP/MVIE");

bool finite(const Vec3& v) { return v.allFinite(); }

// Hold output: the zero-size box {a} (or an empty set when a is not finite).
void hold_output(const Vec3& a, CiriResult& out) {
  out.polytope.clear();
  out.ellipsoid = Ellipsoid{};
  out.ellipsoid.L = Mat3::Identity() * 1e-9;
  if (finite(a)) {
    (void)out.polytope.add_box(a, a);
    out.ellipsoid.c = a;
  } else {
    HalfSpace h1;
    h1.n = Vec3::UnitX();
    h1.d = -1.0;
    HalfSpace h2;
    h2.n = -Vec3::UnitX();
    h2.d = -1.0;
    (void)out.polytope.add(h1);
    (void)out.polytope.add(h2);
  }
  out.seed_b_used = out.ellipsoid.c;
  out.seed_b_clipped = false;
  out.ciri_faces = 0;
  out.points_unseparated = 0;
}

CiriStatus fail(CiriStatus s, const Vec3& a, CiriResult& out) {
  hold_output(a, out);
  out.status = s;
  return s;
}

// Point of segment [a, b] nearest to o.
Vec3 nearest_on_segment(const Vec3& a, const Vec3& b, const Vec3& o) {
  const Vec3 u = b - a;
  const double uu = u.squaredNorm();
  if (uu <= 0.0) return a;
  const double t = std::clamp((o - a).dot(u) / uu, 0.0, 1.0);
  return a + t * u;
}

// How far the seeds are from satisfying n . s <= n . o - delta - margin (<= 0: fine).
double seed_excess(const Vec3& n, const Vec3& o, const Vec3& sa, const Vec3& sb, double delta, double margin) {
  const double d = n.dot(o) - delta;
  return std::max(n.dot(sa), n.dot(sb)) - (d - margin);
}

// Smallest of v[0..n) (+inf when n = 0). Four running minima: the loop's chain is not one
// dependent compare (a floating-point min reduction does not vectorise without fast-math).
double min_of(const double* v, std::size_t n) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double m0 = kInf, m1 = kInf, m2 = kInf, m3 = kInf;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    m0 = v[i] < m0 ? v[i] : m0;
    m1 = v[i + 1] < m1 ? v[i + 1] : m1;
    m2 = v[i + 2] < m2 ? v[i + 2] : m2;
    m3 = v[i + 3] < m3 ? v[i + 3] : m3;
  }
  for (; i < n; ++i) m0 = v[i] < m0 ? v[i] : m0;
  return std::min(std::min(m0, m1), std::min(m2, m3));
}

// Index of the smallest of v[0..n) (first of equals; n when n = 0 or all are +inf / NaN).
std::size_t argmin_of(const double* v, std::size_t n) {
  const double m = min_of(v, n);
  if (!(m < std::numeric_limits<double>::infinity())) return n;
  std::size_t i = 0;
  while (i < n && v[i] != m) ++i;
  return i;
}

// Orthonormal frame with first column x (unit).
Mat3 frame_from_axis(const Vec3& x) {
  const Vec3 helper = std::abs(x[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 y = x.cross(helper).normalized();
  Mat3 r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  return r;
}

// Ellipsoid with principal axes r.col(k) and semi-axes ax[k], centred at c.
Ellipsoid axes_ellipsoid(const Vec3& c, const Mat3& r, const Vec3& ax) {
  Ellipsoid e;
  e.c = c;
  const Mat3 q = r * ax.cwiseAbs2().asDiagonal() * r.transpose();
  e.L = q.llt().matrixL();
  return e;
}

// Needle start: along the segment, half-length |ab|/2 + rho, minor half-axes rho.
Ellipsoid needle_ellipsoid(const Vec3& sa, const Vec3& sb, double rho) {
  const Vec3 ab = sb - sa;
  const double len = ab.norm();
  const Mat3 r = len > 1e-9 ? frame_from_axis(ab / len) : Mat3::Identity();
  return axes_ellipsoid(0.5 * (sa + sb), r, Vec3(0.5 * len + rho, rho, rho));
}

}  // namespace

Ellipsoid Ciri::line_seed_ellipsoid(const Vec3& sa, const Vec3& sb, const Polytope& bounds, double delta) {
  // Line-seed inflation (FIRI/SUPER's first step, before any separation): an ellipsoid about the
  // segment grown until it touches the inflated points. Every point o is pulled delta toward the
  // segment, o' = o - delta (o - q*)/|o - q*| (q* its nearest segment point; |o - q*| > delta
  // after the clip of s_b), and the ellipsoid grows until it reaches the o': approximate touching
  // of the delta-spheres, enough for a metric (step (a)'s faces alone carry the guarantee).
  // Frame: u along the segment (point seed: toward the nearest point), c the midpoint. Every
  // pass writes per-point values (vectorises), then one min over them.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Vec3 c = 0.5 * (sa + sb);
  const double cx = c[0], cy = c[1], cz = c[2];
  const Vec3 ab = sb - sa;
  const double len = ab.norm();
  const double h = 0.5 * len;
  Vec3 u = Vec3::UnitX();
  if (len > 1e-9) {
    u = ab / len;
  } else if (n_points_ > 0) {
    for (std::size_t i = 0; i < n_points_; ++i) {
      const double dx = px_[i] - cx, dy = py_[i] - cy, dz = pz_[i] - cz;
      tmp_[i] = dx * dx + dy * dy + dz * dz;
    }
    const std::size_t nearest = argmin_of(tmp_.data(), n_points_);
    const Vec3 o(px_[nearest] - cx, py_[nearest] - cy, pz_[nearest] - cz);
    if (o.norm() > 1e-9) u = o.normalized();
  }
  const double ux = u[0], uy = u[1], uz = u[2];
  // o' in the frame: key_ = its coordinate along u, w = its part normal to u; tmp_ = |o' - q*|^2.
  for (std::size_t i = 0; i < n_points_; ++i) {
    const double dx = px_[i] - cx, dy = py_[i] - cy, dz = pz_[i] - cz;
    const double x = dx * ux + dy * uy + dz * uz;
    const double xs = std::min(std::max(x, -h), h);  // q* = c + xs u
    const double ex = dx - xs * ux, ey = dy - xs * uy, ez = dz - xs * uz;
    const double e2 = ex * ex + ey * ey + ez * ez;
    const double k = std::max(0.0, 1.0 - delta / std::sqrt(std::max(e2, 1e-300)));
    const double ep = x - xs;  // o - q* along u: nonzero only beyond the ends
    key_[i] = xs + k * ep;
    wx_[i] = k * (ex - ep * ux);
    wy_[i] = k * (ey - ep * uy);
    wz_[i] = k * (ez - ep * uz);
    tmp_[i] = k * k * e2;
  }
  // Semi-axes never beyond the bounds along their own line (and finite with no points).
  const auto reach = [&](const Vec3& a) {
    double t = kLpBox;
    for (const HalfSpace& f : bounds.faces()) {
      const double na = std::abs(f.n.dot(a));
      if (na > 1e-12) t = std::min(t, std::abs(f.d - f.n.dot(c)) / na);
    }
    return t;
  };
  const auto clamp_axis = [](double v, double lo, double hi) { return std::min(std::max(v, lo), std::max(lo, hi)); };
  const double rho0 = clamp_axis(std::sqrt(min_of(tmp_.data(), n_points_)), 1e-3, reach(u));
  // (A) semi-axes (a, r, r) about u, a = h + rho0 (the capsule's ellipsoid, clear of every o'),
  // r grown to the first o' beside the segment: r^2 = min rho'^2 / (1 - x'^2 / a^2).
  const double a0 = h + rho0;
  const double ia2 = 1.0 / (a0 * a0);
  for (std::size_t i = 0; i < n_points_; ++i) {
    const double f = 1.0 - key_[i] * key_[i] * ia2;
    const double rr = wx_[i] * wx_[i] + wy_[i] * wy_[i] + wz_[i] * wz_[i];
    const double q = rr / f;  // unconditional: a division under a condition blocks vectorising
    tmp_[i] = f > 0.0 ? q : kInf;
  }
  const std::size_t touch = argmin_of(tmp_.data(), n_points_);
  Mat3 frame = frame_from_axis(u);
  double r1 = kInf;
  if (touch < n_points_) {
    r1 = std::sqrt(tmp_[touch]);
    const Vec3 w(wx_[touch], wy_[touch], wz_[touch]);
    if (w.norm() > 1e-9) {  // second axis toward the touching point
      frame.col(1) = w.normalized();
      frame.col(2) = u.cross(frame.col(1));
    }
  }
  r1 = clamp_axis(r1, rho0, std::min(reach(frame.col(1)), reach(frame.col(2))));
  // (B) third axis grown across: r3^2 = min z'^2 / (1 - x'^2/a^2 - y'^2/r1^2).
  const double vx = frame(0, 1), vy = frame(1, 1), vz = frame(2, 1);
  const double tx = frame(0, 2), ty = frame(1, 2), tz = frame(2, 2);
  const double ir1 = 1.0 / (r1 * r1);
  for (std::size_t i = 0; i < n_points_; ++i) {
    const double y = wx_[i] * vx + wy_[i] * vy + wz_[i] * vz;
    const double z = wx_[i] * tx + wy_[i] * ty + wz_[i] * tz;
    const double f = 1.0 - key_[i] * key_[i] * ia2 - y * y * ir1;
    const double q = z * z / f;
    tmp_[i] = f > 0.0 ? q : kInf;
  }
  const double r3 = clamp_axis(std::sqrt(min_of(tmp_.data(), n_points_)), r1, reach(frame.col(2)));
  // (C) along the segment: a^2 = min x'^2 / (1 - y'^2/r1^2 - z'^2/r3^2) (the seed's direction).
  const double ir3 = 1.0 / (r3 * r3);
  for (std::size_t i = 0; i < n_points_; ++i) {
    const double y = wx_[i] * vx + wy_[i] * vy + wz_[i] * vz;
    const double z = wx_[i] * tx + wy_[i] * ty + wz_[i] * tz;
    const double f = 1.0 - y * y * ir1 - z * z * ir3;
    const double q = key_[i] * key_[i] / f;
    tmp_[i] = f > 0.0 ? q : kInf;
  }
  const double a = clamp_axis(std::sqrt(min_of(tmp_.data(), n_points_)), a0, reach(u));
  return axes_ellipsoid(c, frame, Vec3(a, r1, r3));
}

std::size_t Ciri::separate(const Ellipsoid& e, const Vec3& sa, const Vec3& sb, double delta, double margin) {
  faces_.truncate(n_bounds_);
  if (n_points_ == 0) return 0;
  // Working copy of every relevant point with its ellipsoid metric key = |L^-1 (o - c)|^2.
  // Structure of arrays and plain loops: this is the hot path (vectorises, no gathers).
  const Mat3 linv = e.L.triangularView<Eigen::Lower>().solve(Mat3::Identity());
  const double l00 = linv(0, 0), l10 = linv(1, 0), l11 = linv(1, 1), l20 = linv(2, 0), l21 = linv(2, 1),
               l22 = linv(2, 2);
  const double cx = e.c[0], cy = e.c[1], cz = e.c[2];
  for (std::size_t i = 0; i < n_points_; ++i) {
    const double dx = px_[i] - cx, dy = py_[i] - cy, dz = pz_[i] - cz;
    const double y0 = l00 * dx;
    const double y1 = l10 * dx + l11 * dy;
    const double y2 = l20 * dx + l21 * dy + l22 * dz;
    wx_[i] = px_[i];
    wy_[i] = py_[i];
    wz_[i] = pz_[i];
    key_[i] = y0 * y0 + y1 * y1 + y2 * y2;
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < n_points_; ++i) best = key_[i] < key_[best] ? i : best;

  const Mat3 qinv = linv.transpose() * linv;  // (L L^T)^-1
  std::size_t n_alive = n_points_;
  while (n_alive > 0) {
    const Vec3 o(wx_[best], wy_[best], wz_[best]);
    // Remove o itself (swap with the last alive point).
    --n_alive;
    wx_[best] = wx_[n_alive];
    wy_[best] = wy_[n_alive];
    wz_[best] = wz_[n_alive];
    key_[best] = key_[n_alive];
    // Normal of the ellipsoid level set through o (FIRI), or the segment normal as fallback.
    const Vec3 q_star = nearest_on_segment(sa, sb, o);
    Vec3 n_seg = o - q_star;
    n_seg /= n_seg.norm();  // the segment is >= delta + margin from o (clipped in inflate)
    Vec3 n = qinv * (o - e.c);
    const double nn = n.norm();
    if (!(nn > 1e-12) || !std::isfinite(nn)) {
      n = n_seg;
    } else {
      n /= nn;
      if (seed_excess(n, o, sa, sb, delta, margin) > 0.0) {
        // Rotate toward n_seg just enough: bisection on the blend weight.
        if (n.dot(n_seg) < -0.999) {
          n = n_seg;
        } else {
          double lo = 0.0;
          double hi = 1.0;
          Vec3 n_hi = n_seg;
          for (int it = 0; it < 14; ++it) {
            const double mid = 0.5 * (lo + hi);
            Vec3 nm = (1.0 - mid) * n + mid * n_seg;
            nm /= nm.norm();
            if (seed_excess(nm, o, sa, sb, delta, margin) <= 0.0) {
              hi = mid;
              n_hi = nm;
            } else {
              lo = mid;
            }
          }
          n = n_hi;
        }
      }
    }
    HalfSpace h;
    h.n = n;
    h.d = n.dot(o) - delta;
    if (faces_.push_back(h) != ContainerStatus::kOk) return n_alive + 1;
    // Drop every point this half-space separates (n . o_j >= d + delta: sphere j outside),
    // compacting in place, and find the next nearest among the rest.
    const double nx = n[0], ny = n[1], nz = n[2];
    const double thr = h.d + delta;
    std::size_t w = 0;
    double best_key = std::numeric_limits<double>::infinity();
    best = 0;
    for (std::size_t k = 0; k < n_alive; ++k) {
      const double x = wx_[k], y = wy_[k], z = wz_[k], kk = key_[k];
      wx_[w] = x;
      wy_[w] = y;
      wz_[w] = z;
      key_[w] = kk;
      const bool keep = nx * x + ny * y + nz * z < thr;
      const bool nearer = keep && kk < best_key;
      best = nearer ? w : best;
      best_key = nearer ? kk : best_key;
      w += keep ? 1u : 0u;
    }
    n_alive = w;
  }
  return 0;
}

bool Ciri::compact_by_facets(const Vec3& inside, const Polytope& bounds) {
  const std::size_t m = best_faces_.size();
  // Square half-size: 4x the largest distance from `inside` to a bounds plane (a box about
  // `inside` then fits with room). A facet vertex beyond half of it means the square may have
  // been too small: the caller falls back to the LP test.
  double extent = 0.0;
  for (const HalfSpace& h : bounds.faces()) extent = std::max(extent, std::abs(h.d - h.n.dot(inside)));
  extent = 4.0 * extent + 1.0;
  for (std::size_t i = 0; i < m; ++i) {
    const HalfSpace& hi = best_faces_[i];
    bool duplicate = false;  // of exact duplicates the first stays
    for (std::size_t j = 0; j < i && !duplicate; ++j) duplicate = best_faces_[j].n == hi.n && best_faces_[j].d == hi.d;
    if (duplicate) {
      facet_kept_[i] = false;
      continue;
    }
    const Vec3 n = hi.n;
    const Vec3 helper = std::abs(n[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = n.cross(helper).normalized();
    const Vec3 e2 = n.cross(e1);
    const Vec3 o = inside + (hi.d - n.dot(inside)) * n;
    std::size_t k = 4;
    poly_a_[0] = o + extent * (e1 + e2);
    poly_a_[1] = o + extent * (e2 - e1);
    poly_a_[2] = o - extent * (e1 + e2);
    poly_a_[3] = o + extent * (e1 - e2);
    Vec3* cur = poly_a_.data();
    Vec3* nxt = poly_b_.data();
    for (std::size_t j = 0; j < m && k >= 3; ++j) {
      if (j == i) continue;
      const HalfSpace& hj = best_faces_[j];
      std::size_t w = 0;
      double sa = hj.signed_distance(cur[k - 1]);
      for (std::size_t v = 0; v < k; ++v) {  // edge (v-1, v): Sutherland-Hodgman
        const Vec3& pa = cur[v == 0 ? k - 1 : v - 1];
        const Vec3& pb = cur[v];
        const double sb = hj.signed_distance(pb);
        if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) nxt[w++] = pa + (sa / (sa - sb)) * (pb - pa);
        if (sb <= 0.0) nxt[w++] = pb;
        sa = sb;
      }
      std::swap(cur, nxt);
      k = w;
    }
    double area2 = 0.0;  // twice the area, in the plane's frame
    bool corner_left = false;
    for (std::size_t v = 0; v < k; ++v) {
      const Vec3 a = cur[v] - o;
      const Vec3 b = cur[(v + 1) % k] - o;
      area2 += a.dot(e1) * b.dot(e2) - a.dot(e2) * b.dot(e1);
      corner_left = corner_left || std::max(std::abs(a.dot(e1)), std::abs(a.dot(e2))) > 0.5 * extent;
    }
    if (corner_left) return false;
    facet_kept_[i] = k >= 3 && std::abs(area2) > 1e-12;
  }
  std::size_t w = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (facet_kept_[i]) best_faces_[w++] = best_faces_[i];
  }
  best_faces_.truncate(w);
  return true;
}

std::size_t Ciri::restore_excluders(double delta) {
  // faces_ (all candidates) -> only those compaction removed: it kept the order, so a walk of
  // both lists in step finds them.
  std::size_t j = 0;
  std::size_t w = 0;
  std::size_t kept_bounds = 0;  // the bounds came first and stay first
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const HalfSpace& h = faces_[i];
    if (j < best_faces_.size() && h.n == best_faces_[j].n && h.d == best_faces_[j].d) {
      ++j;
      kept_bounds += i < n_bounds_ ? 1u : 0u;
    } else {
      faces_[w++] = h;
    }
  }
  faces_.truncate(w);
  // A removed face can still be the only one that excludes some sphere (the set is the same, but
  // the guarantee is per face): for each, the points it excludes (one plain pass) are checked
  // against the kept faces (bounds faces exclude none of the loaded points: skipped) until one is
  // found that none excludes; then the face goes back and covers all of its points.
  const double r = delta * (1.0 - HalfSpace::kTangentTolerance);
  std::size_t left = 0;
  for (const HalfSpace& rf : faces_) {
    const double nx = rf.n[0], ny = rf.n[1], nz = rf.n[2], d = rf.d;
    for (std::size_t i = 0; i < n_points_; ++i) tmp_[i] = nx * px_[i] + ny * py_[i] + nz * pz_[i] - d;
    for (std::size_t i = 0; i < n_points_; ++i) {
      if (tmp_[i] < r) continue;
      const Vec3 o(px_[i], py_[i], pz_[i]);
      bool covered = false;
      for (std::size_t f = kept_bounds; f < best_faces_.size() && !covered; ++f) {
        covered = best_faces_[f].excludes_ball(o, delta);
      }
      if (covered) continue;
      if (best_faces_.push_back(rf) != ContainerStatus::kOk) ++left;
      break;
    }
  }
  return left;
}

std::size_t Ciri::count_unseparated(std::span<const HalfSpace> faces, double delta) const {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n_points_; ++i) {
    const Vec3 o(px_[i], py_[i], pz_[i]);
    bool separated = false;
    for (const HalfSpace& h : faces) {
      if (h.excludes_ball(o, delta)) {
        separated = true;
        break;
      }
    }
    if (!separated) ++count;
  }
  return count;
}

CiriStatus Ciri::inflate(const Vec3& seed_a, const Vec3& seed_b, std::span<const Vec3> points,
                         const Polytope& bounds, const CiriParams& params, CiriResult& out) {
  out.iterations = 0;
  out.points_used = 0;
  out.last_mvie = MvieStatus::kOk;
  const double delta = params.robot_radius;
  if (!finite(seed_a) || !finite(seed_b)) return fail(CiriStatus::kInvalidInput, seed_a, out);
  if (!(delta >= 0.0) || !std::isfinite(delta) || !(params.seed_margin >= 0.0) ||
      !std::isfinite(params.seed_margin) || !(params.initial_radius > 0.0) ||
      !std::isfinite(params.initial_radius) || !(params.min_volume_gain >= 0.0) || params.max_iterations == 0 ||
      params.max_iterations > cap::kMaxCiriIterations) {
    return fail(CiriStatus::kInvalidInput, seed_a, out);
  }
  if (points.size() > cap::kMaxObstaclePoints || bounds.empty()) return fail(CiriStatus::kInvalidInput, seed_a, out);
  for (const HalfSpace& h : bounds.faces()) {
    if (!finite(h.n) || !std::isfinite(h.d) || std::abs(h.n.norm() - 1.0) > 1e-6) {
      return fail(CiriStatus::kInvalidInput, seed_a, out);
    }
  }
  if (!bounds.contains(seed_a, 1e-9) || !bounds.contains(seed_b, 1e-9)) {
    return fail(CiriStatus::kInvalidInput, seed_a, out);
  }

  // Relevant points: finite (else invalid), and whose sphere reaches inside the bounds. Plain
  // loops over structure-of-arrays: load (finite check), the largest bounds distance per point
  // (tmp_), then one compaction; dmin2_a = the nearest point to s_a.
  const std::size_t n_in = points.size();
  unsigned not_finite = 0;
  const double ax = seed_a[0], ay = seed_a[1], az = seed_a[2];
  for (std::size_t i = 0; i < n_in; ++i) {
    const double x = points[i][0], y = points[i][1], z = points[i][2];
    not_finite |= static_cast<unsigned>(!(x - x == 0.0)) | static_cast<unsigned>(!(y - y == 0.0)) |
                  static_cast<unsigned>(!(z - z == 0.0));  // x - x is NaN for NaN and inf
    px_[i] = x;
    py_[i] = y;
    pz_[i] = z;
    const double dx = x - ax, dy = y - ay, dz = z - az;
    key_[i] = dx * dx + dy * dy + dz * dz;
    tmp_[i] = -std::numeric_limits<double>::infinity();
  }
  if (not_finite != 0) return fail(CiriStatus::kInvalidInput, seed_a, out);
  const double dmin2_a = min_of(key_.data(), n_in);
  for (const HalfSpace& h : bounds.faces()) {
    const double nx = h.n[0], ny = h.n[1], nz = h.n[2], d = h.d;
    for (std::size_t i = 0; i < n_in; ++i) {
      const double sd = nx * px_[i] + ny * py_[i] + nz * pz_[i] - d;
      tmp_[i] = sd > tmp_[i] ? sd : tmp_[i];
    }
  }
  n_points_ = 0;
  for (std::size_t i = 0; i < n_in; ++i) {  // keep the spheres no bounds face excludes
    const double x = px_[i], y = py_[i], z = pz_[i];
    px_[n_points_] = x;
    py_[n_points_] = y;
    pz_[n_points_] = z;
    n_points_ += tmp_[i] < delta ? 1u : 0u;
  }
  const double dmin_a = std::sqrt(dmin2_a);
  if (dmin_a < delta) return fail(CiriStatus::kSeedInObstacle, seed_a, out);
  out.points_used = static_cast<std::uint32_t>(n_points_);
  // Effective margin: half the clearance of s_a when that is smaller than seed_margin.
  const double margin = std::min(params.seed_margin, 0.5 * (dmin_a - delta));

  // Pull s_b back to the last point of the segment with clearance > delta + margin.
  const Vec3 u = seed_b - seed_a;
  const double uu = u.squaredNorm();
  double t_max = 1.0;
  if (uu > 0.0) {
    // Entry of the segment into each sphere (o, delta + margin): t1 = (-b - sqrt(disc)) / uu.
    const double r = delta + margin;
    const double ux = u[0], uy = u[1], uz = u[2];
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n_points_; ++i) {
      const double wx = ax - px_[i], wy = ay - py_[i], wz = az - pz_[i];
      const double b = wx * ux + wy * uy + wz * uz;
      const double cc = wx * wx + wy * wy + wz * wz - r * r;  // >= 0: s_a has clearance >= delta + 2 margin
      const double disc = b * b - uu * cc;
      const double t1 = (-b - std::sqrt(std::max(disc, 0.0))) / uu;  // unconditional (vectorises)
      tmp_[i] = (disc > 0.0 && b < 0.0) ? t1 : kInf;  // else no entry, or moving away from o
    }
    const double t1 = min_of(tmp_.data(), n_points_);
    if (t1 < t_max) t_max = std::max(0.0, t1 * (1.0 - 1e-9) - 1e-12);
  }
  const Vec3 sa = seed_a;
  const Vec3 sb = seed_a + t_max * u;
  out.seed_b_used = sb;
  out.seed_b_clipped = t_max < 1.0;

  Ellipsoid e = params.start == CiriStart::kLineSeed ? line_seed_ellipsoid(sa, sb, bounds, delta)
                                                     : needle_ellipsoid(sa, sb, params.initial_radius);

  faces_.clear();
  for (const HalfSpace& h : bounds.faces()) (void)faces_.push_back(h);
  n_bounds_ = faces_.size();

  double best_volume = -1.0;
  Ellipsoid best_e = e;
  best_faces_.clear();
  std::size_t best_unseparated = 0;
  bool mvie_short = false;
  double prev_volume = -1.0;
  for (std::size_t it = 0; it < params.max_iterations; ++it) {
    const std::size_t unseparated = separate(e, sa, sb, delta, margin);
    ++out.iterations;
    Ellipsoid next;
    const MvieStatus ms = mvie(faces_.span(), next, params.mvie, &e);
    out.last_mvie = ms;
    if (ms != MvieStatus::kOk && ms != MvieStatus::kNotConverged) {
      // No interior (should not happen: the seeds keep a margin). Keep the last good pair, or
      // this polytope with the previous ellipsoid when there is none.
      mvie_short = true;
      if (best_volume < 0.0) {
        best_faces_ = faces_;
        best_e = e;
        best_unseparated = unseparated;
      }
      break;
    }
    if (ms == MvieStatus::kNotConverged) mvie_short = true;
    const double vol = next.volume();
    if (vol > best_volume) {
      best_volume = vol;
      best_e = next;
      best_faces_ = faces_;
      best_unseparated = unseparated;
    }
    const bool small_gain = prev_volume > 0.0 && vol < prev_volume * (1.0 + params.min_volume_gain);
    prev_volume = vol;
    e = next;
    if (small_gain) break;
  }

  // Output: best polytope without redundant faces (bounds first, as they came), cut to
  // kMaxPolytopeFaces if needed. faces_ keeps every candidate for restore_excluders().
  faces_ = best_faces_;
  if (!compact_by_facets(best_e.c, bounds)) {
    std::size_t kept = best_faces_.size();
    const RedundancyStatus rs = compact_nonredundant_faces(best_faces_.span(), kept, 1e-9, &best_e);
    (void)rs;  // kEmpty/kInvalidInput cannot happen (seeds inside, faces checked); all are kept then
    best_faces_.truncate(kept);
  }
  const std::size_t left = restore_excluders(delta);
  bool capacity = best_unseparated > 0 || left > 0;
  out.polytope.clear();
  std::size_t from_points = 0;
  for (std::size_t i = 0; i < best_faces_.size(); ++i) {
    if (out.polytope.add(best_faces_[i]) != ContainerStatus::kOk) {
      capacity = true;
      break;
    }
  }
  // Faces came in order: surviving bounds faces, then CIRI faces nearest-first.
  std::size_t n_bounds_left = 0;
  for (const HalfSpace& h : out.polytope.faces()) {
    for (std::size_t b = 0; b < bounds.size(); ++b) {
      if (h.n == bounds[b].n && h.d == bounds[b].d) {
        ++n_bounds_left;
        break;
      }
    }
  }
  from_points = out.polytope.size() - n_bounds_left;
  out.ciri_faces = static_cast<std::uint32_t>(from_points);
  out.ellipsoid = best_e;
  out.points_unseparated =
      capacity ? static_cast<std::uint32_t>(count_unseparated(out.polytope.faces().span(), delta)) : 0u;
  if (capacity) {
    out.status = CiriStatus::kFaceCapacity;
  } else if (mvie_short) {
    out.status = CiriStatus::kMvieNotConverged;
  } else {
    out.status = CiriStatus::kOk;
  }
  return out.status;
}

FarSeparation Ciri::separate_far(const Vec3& seed_a, std::span<const Vec3> far, const CiriParams& params,
                                 CiriResult& out) {
  FarSeparation fs;
  fs.checked = static_cast<std::uint32_t>(far.size());
  if (far.empty()) return fs;
  const double delta = params.robot_radius;
  const bool usable = out.status == CiriStatus::kOk || out.status == CiriStatus::kMvieNotConverged ||
                      out.status == CiriStatus::kFaceCapacity;
  const auto excluded = [&](const Vec3& o) {
    for (const HalfSpace& h : out.polytope.faces()) {
      if (h.excludes_ball(o, delta)) return true;
    }
    return false;
  };
  if (!usable || !finite(seed_a) || !(delta >= 0.0) || !std::isfinite(delta)) {
    for (const Vec3& o : far) fs.left += excluded(o) ? 0u : 1u;
    return fs;
  }
  // Load the points the polytope leaves in and the seed rule can separate: >= delta + seed_margin
  // from the segment {s_a, s_b_used} (n* then keeps both seeds inside, as in inflate()).
  const Vec3 sa = seed_a;
  const Vec3 sb = out.seed_b_used;
  const double margin = params.seed_margin;
  const double need = delta + margin;
  n_points_ = 0;
  std::uint32_t skipped = 0;
  for (const Vec3& o : far) {
    if (!o.allFinite() || excluded(o)) continue;
    if ((o - nearest_on_segment(sa, sb, o)).norm() < need || n_points_ == px_.size()) {
      ++skipped;
      continue;
    }
    px_[n_points_] = o[0];
    py_[n_points_] = o[1];
    pz_[n_points_] = o[2];
    ++n_points_;
  }
  if (n_points_ == 0) {
    fs.left = skipped;
    return fs;
  }
  faces_.clear();
  for (const HalfSpace& h : out.polytope.faces()) (void)faces_.push_back(h);
  n_bounds_ = faces_.size();
  const std::size_t unseparated = separate(out.ellipsoid, sa, sb, delta, margin);
  fs.separated = static_cast<std::uint32_t>(n_points_ - unseparated);
  for (std::size_t i = n_bounds_; i < faces_.size(); ++i) {
    if (out.polytope.add(faces_[i]) != ContainerStatus::kOk) break;
    ++fs.faces_added;
  }
  out.ciri_faces += fs.faces_added;
  // Count what is still in: the points not loaded, and any whose face did not fit.
  fs.left = skipped;
  if (unseparated > 0 || n_bounds_ + fs.faces_added < faces_.size()) {
    fs.left += static_cast<std::uint32_t>(count_unseparated(out.polytope.faces().span(), delta));
  }
  return fs;
}

}  // namespace irbl::geom
