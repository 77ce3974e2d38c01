// The world's obstacle index (an x-y grid and a 3-D grid, both CSR) and the queries that use it:
// ray casts (3-D DDA) and distances (ring search over the x-y grid).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "irbl/models/world.hpp"

namespace irbl::models {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void World::add(const Obstacle& ob) {
  obstacles_.push_back(ob);
  indexed_ = false;
}

void World::clear_obstacles() {
  obstacles_.clear();
  indexed_ = false;
}

bool World::build_index(double cell) {
  cell_ = cell > 0.0 ? cell : 2.0;
  indexed_ = false;
  lo_ = Vec3::Constant(kInf);
  hi_ = Vec3::Constant(-kInf);
  for (const Obstacle& ob : obstacles_) {
    Vec3 a, b;
    ob.bounds(&a, &b);
    lo_ = lo_.cwiseMin(a);
    hi_ = hi_.cwiseMax(b);
  }
  cell_start_.clear();
  cell_items_.clear();
  c3_start_.clear();
  c3_items_.clear();
  bound_.clear();
  nx_ = ny_ = 0;
  n3_[0] = n3_[1] = n3_[2] = 0;
  if (obstacles_.empty()) {
    indexed_ = true;
    return true;
  }
  if (!lo_.allFinite() || !hi_.allFinite()) return false;
  // Grid sizes in double first: a span of 1e300 m must be refused, not cast to long.
  auto cells_along = [](double span, double edge) { return std::max(1.0, std::ceil(span / edge)); };
  const double nx = cells_along(hi_.x() - lo_.x(), cell_), ny = cells_along(hi_.y() - lo_.y(), cell_);
  const double edge3 = cell_ * 0.75;
  double n3[3];
  for (int k = 0; k < 3; ++k) n3[k] = cells_along(hi_[k] - lo_[k], edge3);
  const auto max_cells = static_cast<double>(kMaxIndexCells);
  if (!(nx * ny <= max_cells) || !(n3[0] * n3[1] * n3[2] <= max_cells)) return false;
  // Entries: each obstacle is listed in every cell its bounds touch (at most the grid's cells along
  // an axis), so the lists are bounded before they are filled.
  auto touched = [](double a, double b, double edge, double n) {
    return std::clamp(std::floor((b - a) / edge) + 2, 1.0, n);
  };
  double entries = 0, entries3 = 0;
  for (const Obstacle& ob : obstacles_) {
    Vec3 a, b;
    ob.bounds(&a, &b);
    entries += touched(a.x(), b.x(), cell_, nx) * touched(a.y(), b.y(), cell_, ny);
    entries3 +=
        touched(a.x(), b.x(), edge3, n3[0]) * touched(a.y(), b.y(), edge3, n3[1]) * touched(a.z(), b.z(), edge3, n3[2]);
  }
  const auto max_entries = static_cast<double>(kMaxIndexEntries);
  if (!(entries <= max_entries) || !(entries3 <= max_entries)) return false;
  for (const Obstacle& ob : obstacles_) {
    Vec3 a, b;
    ob.bounds(&a, &b);
    const Vec3 c = 0.5 * (a + b);
    // Circle around the x-y footprint (exact for cylinders and spheres, circumscribed for boxes).
    const double r = ob.kind == ObstacleKind::kBox ? 0.5 * std::hypot(b.x() - a.x(), b.y() - a.y()) : ob.radius;
    bound_.push_back({c.x(), c.y(), r * (1.0 + 1e-12) + 1e-12, a.z(), b.z()});
  }
  gx0_ = lo_.x();
  gy0_ = lo_.y();
  nx_ = static_cast<long>(nx);
  ny_ = static_cast<long>(ny);
  const auto ncells = static_cast<std::size_t>(nx_ * ny_);
  std::vector<std::uint32_t> count(ncells + 1, 0);
  auto range = [&](const Obstacle& ob, long* x0, long* x1, long* y0, long* y1) {
    Vec3 a, b;
    ob.bounds(&a, &b);
    cell_of(a.x(), a.y(), x0, y0);
    cell_of(b.x(), b.y(), x1, y1);
    *x0 = std::clamp(*x0, 0L, nx_ - 1);
    *x1 = std::clamp(*x1, 0L, nx_ - 1);
    *y0 = std::clamp(*y0, 0L, ny_ - 1);
    *y1 = std::clamp(*y1, 0L, ny_ - 1);
  };
  for (const Obstacle& ob : obstacles_) {
    long x0, x1, y0, y1;
    range(ob, &x0, &x1, &y0, &y1);
    for (long y = y0; y <= y1; ++y)
      for (long x = x0; x <= x1; ++x) ++count[static_cast<std::size_t>(y * nx_ + x)];
  }
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t k = 0; k < ncells; ++k) cell_start_[k + 1] = cell_start_[k] + count[k];
  cell_items_.assign(cell_start_[ncells], 0);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    long x0, x1, y0, y1;
    range(obstacles_[i], &x0, &x1, &y0, &y1);
    for (long y = y0; y <= y1; ++y)
      for (long x = x0; x <= x1; ++x)
        cell_items_[fill[static_cast<std::size_t>(y * nx_ + x)]++] = static_cast<std::uint32_t>(i);
  }
  // 3-D grid for ray casting (canopy and trunks land in different cells).
  cell3_ = edge3;
  g3_lo_ = lo_;
  for (int k = 0; k < 3; ++k) n3_[k] = static_cast<long>(n3[k]);
  const auto n3cells = static_cast<std::size_t>(n3_[0] * n3_[1] * n3_[2]);
  auto range3 = [&](const Obstacle& ob, long* a0, long* a1) {
    Vec3 a, b;
    ob.bounds(&a, &b);
    for (int k = 0; k < 3; ++k) {
      a0[k] = std::clamp(static_cast<long>(std::floor((a[k] - g3_lo_[k]) / cell3_)), 0L, n3_[k] - 1);
      a1[k] = std::clamp(static_cast<long>(std::floor((b[k] - g3_lo_[k]) / cell3_)), 0L, n3_[k] - 1);
    }
  };
  std::vector<std::uint32_t> count3(n3cells + 1, 0);
  auto index3 = [&](long x, long y, long z) { return static_cast<std::size_t>((z * n3_[1] + y) * n3_[0] + x); };
  for (const Obstacle& ob : obstacles_) {
    long a0[3], a1[3];
    range3(ob, a0, a1);
    for (long z = a0[2]; z <= a1[2]; ++z)
      for (long y = a0[1]; y <= a1[1]; ++y)
        for (long x = a0[0]; x <= a1[0]; ++x) ++count3[index3(x, y, z)];
  }
  c3_start_.assign(n3cells + 1, 0);
  for (std::size_t k = 0; k < n3cells; ++k) c3_start_[k + 1] = c3_start_[k] + count3[k];
  c3_items_.assign(c3_start_[n3cells], 0);
  std::vector<std::uint32_t> fill3(c3_start_.begin(), c3_start_.end() - 1);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    long a0[3], a1[3];
    range3(obstacles_[i], a0, a1);
    for (long z = a0[2]; z <= a1[2]; ++z)
      for (long y = a0[1]; y <= a1[1]; ++y)
        for (long x = a0[0]; x <= a1[0]; ++x) c3_items_[fill3[index3(x, y, z)]++] = static_cast<std::uint32_t>(i);
  }
  indexed_ = true;
  return true;
}

void World::cell_of(double x, double y, long* cx, long* cy) const {
  *cx = static_cast<long>(std::floor((x - gx0_) / cell_));
  *cy = static_cast<long>(std::floor((y - gy0_) / cell_));
}

double World::raycast_obstacles(const Vec3& o, const Vec3& d, double t_min, double t_max, int* which) const {
  *which = -2;
  if (!indexed_ || obstacles_.empty()) return kInf;
  // Clip the ray to the 3-D grid's box.
  double t0 = t_min;
  double t1 = t_max;
  Vec3 ghi;
  for (int k = 0; k < 3; ++k) {
    ghi[k] = g3_lo_[k] + static_cast<double>(n3_[k]) * cell3_;
    if (d[k] == 0.0) {
      if (o[k] < g3_lo_[k] || o[k] > ghi[k]) return kInf;
      continue;
    }
    double a = (g3_lo_[k] - o[k]) / d[k];
    double b = (ghi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return kInf;

  // 3-D DDA (Amanatides & Woo) from t0 to t1.
  const Vec3 p = o + t0 * d;
  long c[3], step[3];
  double t_next[3], dt[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = std::clamp(static_cast<long>(std::floor((p[k] - g3_lo_[k]) / cell3_)), 0L, n3_[k] - 1);
    step[k] = d[k] > 0.0 ? 1 : -1;
    if (d[k] == 0.0) {
      t_next[k] = kInf;
      dt[k] = kInf;
    } else {
      const double edge = g3_lo_[k] + static_cast<double>(d[k] > 0.0 ? c[k] + 1 : c[k]) * cell3_;
      t_next[k] = (edge - o[k]) / d[k];
      dt[k] = cell3_ / std::abs(d[k]);
    }
  }
  const double hn = std::hypot(d.x(), d.y());
  double best = kInf;
  int best_i = -2;
  for (;;) {
    const std::size_t k = static_cast<std::size_t>((c[2] * n3_[1] + c[1]) * n3_[0] + c[0]);
    for (std::uint32_t j = c3_start_[k]; j < c3_start_[k + 1]; ++j) {
      const std::uint32_t i = c3_items_[j];
      const Bound& bd = bound_[i];
      // The ray's x-y line must pass within the obstacle's bounding circle.
      const double wx = bd.cx - o.x(), wy = bd.cy - o.y();
      if (std::abs(wx * d.y() - wy * d.x()) > bd.r * hn) continue;
      const double t = intersect_ray(obstacles_[i], o, d, t_min, std::min(t_max, best));
      if (t < best) {
        best = t;
        best_i = static_cast<int>(i);
      }
    }
    const int axis = t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2) : (t_next[1] < t_next[2] ? 1 : 2);
    const double t_exit = t_next[axis];
    if (best <= t_exit || t_exit >= t1) break;
    c[axis] += step[axis];
    if (c[axis] < 0 || c[axis] >= n3_[axis]) break;
    t_next[axis] += dt[axis];
  }
  *which = best_i;
  return best;
}

RayHit World::raycast(const Vec3& o, const Vec3& d, double t_max, double t_min) const {
  RayHit h;
  h.obstacle = -2;
  int which = -2;
  // The ground first: a downward ray need not walk the grid past it.
  double t_ground = kInf;
  if (ground_enabled_ && d.z() < 0.0) {
    const double tg = (ground_z_ - o.z()) / d.z();
    if (tg > t_min && tg <= t_max) t_ground = tg;
  }
  const double t = raycast_obstacles(o, d, t_min, std::min(t_max, t_ground), &which);
  if (t < kInf) {
    h.t = t;
    h.obstacle = which;
    h.reflectivity = obstacles_[static_cast<std::size_t>(which)].reflectivity;
  }
  if (t_ground < h.t) {
    h.t = t_ground;
    h.obstacle = -1;
    h.reflectivity = ground_reflectivity;
  }
  return h;
}

double World::distance(const Vec3& p, double max_radius) const {
  if (!indexed_ || nx_ == 0) return kInf;
  long cx, cy;
  cell_of(p.x(), p.y(), &cx, &cy);
  double best = kInf;
  for (long ring = 0;; ++ring) {
    const long x0 = cx - ring, x1 = cx + ring, y0 = cy - ring, y1 = cy + ring;
    // Visit the cells of this ring that lie inside the grid.
    auto visit = [&](long x, long y) {
      if (x < 0 || x >= nx_ || y < 0 || y >= ny_) return;
      const std::size_t k = static_cast<std::size_t>(y * nx_ + x);
      for (std::uint32_t j = cell_start_[k]; j < cell_start_[k + 1]; ++j) {
        const std::uint32_t i = cell_items_[j];
        // The x-y bounding circle bounds the distance from below: skip what cannot beat best.
        const Bound& bd = bound_[i];
        const double ex = p.x() - bd.cx, ey = p.y() - bd.cy, reach = best + bd.r;
        if (best < kInf && reach > 0.0 && ex * ex + ey * ey >= reach * reach) continue;
        best = std::min(best, signed_distance(obstacles_[i], p));
      }
    };
    for (long y = std::max(y0, 0L); y <= std::min(y1, ny_ - 1); ++y) {
      if (y == y0 || y == y1) {
        for (long x = std::max(x0, 0L); x <= std::min(x1, nx_ - 1); ++x) visit(x, y);
      } else {
        visit(x0, y);
        if (x1 != x0) visit(x1, y);
      }
    }
    // Any obstacle not met yet lies wholly outside the (2 ring + 1)^2 block of cells: bound its
    // distance by the gap from p to the block's sides that still have grid cells beyond them.
    double bound = kInf;
    if (x0 > 0) bound = std::min(bound, p.x() - (gx0_ + static_cast<double>(x0) * cell_));
    if (x1 < nx_ - 1) bound = std::min(bound, gx0_ + static_cast<double>(x1 + 1) * cell_ - p.x());
    if (y0 > 0) bound = std::min(bound, p.y() - (gy0_ + static_cast<double>(y0) * cell_));
    if (y1 < ny_ - 1) bound = std::min(bound, gy0_ + static_cast<double>(y1 + 1) * cell_ - p.y());
    if (best <= bound || bound == kInf) break;
    // Nothing within max_radius: return a lower bound on the true distance that exceeds it.
    if (bound > max_radius) return std::min(best, bound);
  }
  return best;
}

double World::distance_with_ground(const Vec3& p) const {
  double d = distance(p);
  if (ground_enabled_) d = std::min(d, p.z() - ground_z_);
  return d;
}

}  // namespace irbl::models
