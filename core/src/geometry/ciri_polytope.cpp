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

}  // namespace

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
    for (std::size_t k = 0; k < n_alive; ++k) {
      const double x = wx_[k], y = wy_[k], z = wz_[k], kk = key_[k];
      wx_[w] = x;
      wy_[w] = y;
      wz_[w] = z;
      key_[w] = kk;
      w += (nx * x + ny * y + nz * z < thr) ? 1u : 0u;
    }
    n_alive = w;
    best = 0;
    for (std::size_t k = 1; k < n_alive; ++k) best = key_[k] < key_[best] ? k : best;
  }
  return 0;
}

std::size_t Ciri::restore_excluders(double delta) {
  // faces_ (all candidates) -> only those compaction removed: it kept the order, so a walk of
  // both lists in step finds them.
  std::size_t j = 0;
  std::size_t w = 0;
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const HalfSpace& h = faces_[i];
    if (j < best_faces_.size() && h.n == best_faces_[j].n && h.d == best_faces_[j].d) {
      ++j;
    } else {
      faces_[w++] = h;
    }
  }
  faces_.truncate(w);
  // Points no kept face excludes: every kept face drops the points it excludes (compaction, as
  // in separate()); the nearest-point faces come first and drop most.
  const double r = delta * (1.0 - HalfSpace::kTangentTolerance);
  std::size_t n_alive = n_points_;
  for (std::size_t i = 0; i < n_alive; ++i) {
    wx_[i] = px_[i];
    wy_[i] = py_[i];
    wz_[i] = pz_[i];
  }
  const auto drop = [&](const HalfSpace& h) {
    const double nx = h.n[0], ny = h.n[1], nz = h.n[2];
    const double thr = h.d + r;
    std::size_t k = 0;
    for (std::size_t i = 0; i < n_alive; ++i) {
      const double x = wx_[i], y = wy_[i], z = wz_[i];
      wx_[k] = x;
      wy_[k] = y;
      wz_[k] = z;
      k += (nx * x + ny * y + nz * z < thr) ? 1u : 0u;
    }
    n_alive = k;
  };
  for (std::size_t f = 0; f < best_faces_.size() && n_alive > 0; ++f) drop(best_faces_[f]);
  // A redundant face can still be the only one that excludes a sphere (the set is the same, but
  // the guarantee is per face): put it back. Points none excludes are counted (capacity only).
  std::size_t left = 0;
  while (n_alive > 0) {
    const Vec3 o(wx_[n_alive - 1], wy_[n_alive - 1], wz_[n_alive - 1]);
    std::size_t f = 0;
    while (f < faces_.size() && !faces_[f].excludes_ball(o, delta)) ++f;
    if (f == faces_.size() || best_faces_.push_back(faces_[f]) != ContainerStatus::kOk) {
      ++left;
      --n_alive;
      continue;
    }
    drop(faces_[f]);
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

  // Relevant points: finite (else invalid), and whose sphere reaches inside the bounds.
  n_points_ = 0;
  double dmin2_a = std::numeric_limits<double>::infinity();
  const double ax = seed_a[0], ay = seed_a[1], az = seed_a[2];
  const std::size_t nb = bounds.size();
  for (const Vec3& o : points) {
    const double x = o[0], y = o[1], z = o[2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      return fail(CiriStatus::kInvalidInput, seed_a, out);
    }
    const double dx = x - ax, dy = y - ay, dz = z - az;
    dmin2_a = std::min(dmin2_a, dx * dx + dy * dy + dz * dz);
    bool cut = false;  // a bounds face already excludes its sphere
    for (std::size_t b = 0; b < nb && !cut; ++b) {
      const HalfSpace& h = bounds[b];
      cut = h.n[0] * x + h.n[1] * y + h.n[2] * z - h.d >= delta;
    }
    if (cut) continue;
    px_[n_points_] = x;
    py_[n_points_] = y;
    pz_[n_points_] = z;
    ++n_points_;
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
    const double r = delta + margin;
    const double ux = u[0], uy = u[1], uz = u[2];
    for (std::size_t i = 0; i < n_points_; ++i) {
      const double wx = ax - px_[i], wy = ay - py_[i], wz = az - pz_[i];
      const double b = wx * ux + wy * uy + wz * uz;
      const double cc = wx * wx + wy * wy + wz * wz - r * r;  // >= 0: s_a has clearance >= delta + 2 margin
      const double disc = b * b - uu * cc;
      if (disc <= 0.0 || b >= 0.0) continue;  // no entry, or moving away from o
      const double t1 = (-b - std::sqrt(disc)) / uu;
      if (t1 < t_max) t_max = std::max(0.0, t1 * (1.0 - 1e-9) - 1e-12);
    }
  }
  const Vec3 sa = seed_a;
  const Vec3 sb = seed_a + t_max * u;
  out.seed_b_used = sb;
  out.seed_b_clipped = t_max < 1.0;

  // Initial ellipsoid: along the segment, half-length |ab|/2 + rho, minor half-axes rho.
  const double rho = params.initial_radius;
  Ellipsoid e;
  e.c = 0.5 * (sa + sb);
  {
    const Vec3 ab = sb - sa;
    const double len = ab.norm();
    Mat3 r = Mat3::Identity();
    if (len > 1e-9) {
      const Vec3 x = ab / len;
      const Vec3 helper = std::abs(x[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
      const Vec3 y = x.cross(helper).normalized();
      r.col(0) = x;
      r.col(1) = y;
      r.col(2) = x.cross(y);
    }
    const Vec3 axes(0.5 * len + rho, rho, rho);
    const Mat3 q = r * axes.cwiseAbs2().asDiagonal() * r.transpose();
    e.L = q.llt().matrixL();
  }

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
  std::size_t kept = best_faces_.size();
  const RedundancyStatus rs = compact_nonredundant_faces(best_faces_.span(), kept);
  (void)rs;  // kEmpty/kInvalidInput cannot happen (seeds inside, faces checked); all are kept then
  best_faces_.truncate(kept);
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
