#include "irbl/hal/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace irbl::hal::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

inline void take(double t, double t_min, double t_max, double* best) {
  if (t > t_min && t <= t_max && t < *best) *best = t;
}
}  // namespace

// ---- primitives ----------------------------------------------------------------------------------

Obstacle Obstacle::cylinder(double x, double y, double z0, double z1, double r, double refl) {
  Obstacle o;
  o.kind = ObstacleKind::kCylinder;
  o.p0 = Vec3(x, y, std::min(z0, z1));
  o.p1 = Vec3(x, y, std::max(z0, z1));
  o.radius = r;
  o.reflectivity = refl;
  return o;
}

Obstacle Obstacle::sphere(const Vec3& c, double r, double refl) {
  Obstacle o;
  o.kind = ObstacleKind::kSphere;
  o.p0 = c;
  o.p1 = c;
  o.radius = r;
  o.reflectivity = refl;
  return o;
}

Obstacle Obstacle::box(const Vec3& lo, const Vec3& hi, double refl) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.p0 = lo.cwiseMin(hi);
  o.p1 = lo.cwiseMax(hi);
  o.reflectivity = refl;
  return o;
}

void Obstacle::bounds(Vec3* lo, Vec3* hi) const {
  switch (kind) {
    case ObstacleKind::kCylinder:
      *lo = Vec3(p0.x() - radius, p0.y() - radius, p0.z());
      *hi = Vec3(p0.x() + radius, p0.y() + radius, p1.z());
      return;
    case ObstacleKind::kSphere:
      *lo = p0 - Vec3::Constant(radius);
      *hi = p0 + Vec3::Constant(radius);
      return;
    case ObstacleKind::kBox:
      *lo = p0;
      *hi = p1;
      return;
  }
}

double intersect_ray(const Obstacle& ob, const Vec3& o, const Vec3& d, double t_min, double t_max) {
  double best = kInf;
  switch (ob.kind) {
    case ObstacleKind::kCylinder: {
      const double ox = o.x() - ob.p0.x();
      const double oy = o.y() - ob.p0.y();
      const double r2 = ob.radius * ob.radius;
      const double a = d.x() * d.x() + d.y() * d.y();
      if (a > 0.0) {  // side wall: |o_xy + t d_xy - c| = r
        const double b = ox * d.x() + oy * d.y();  // half of the usual b
        const double c = ox * ox + oy * oy - r2;
        const double disc = b * b - a * c;
        if (disc >= 0.0) {
          const double s = std::sqrt(disc);
          for (const double t : {(-b - s) / a, (-b + s) / a}) {
            const double z = o.z() + t * d.z();
            if (z >= ob.p0.z() && z <= ob.p1.z()) take(t, t_min, t_max, &best);
          }
        }
      }
      if (d.z() != 0.0) {  // end caps
        for (const double zc : {ob.p0.z(), ob.p1.z()}) {
          const double t = (zc - o.z()) / d.z();
          const double x = ox + t * d.x();
          const double y = oy + t * d.y();
          if (x * x + y * y <= r2) take(t, t_min, t_max, &best);
        }
      }
      return best;
    }
    case ObstacleKind::kSphere: {
      const Vec3 oc = o - ob.p0;
      const double a = d.squaredNorm();
      if (!(a > 0.0)) return kInf;
      const double b = oc.dot(d);
      const double c = oc.squaredNorm() - ob.radius * ob.radius;
      const double disc = b * b - a * c;
      if (disc < 0.0) return kInf;
      const double s = std::sqrt(disc);
      take((-b - s) / a, t_min, t_max, &best);
      if (best == kInf) take((-b + s) / a, t_min, t_max, &best);
      return best;
    }
    case ObstacleKind::kBox: {
      double t_near = -kInf;
      double t_far = kInf;
      for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
          if (o[k] < ob.p0[k] || o[k] > ob.p1[k]) return kInf;
          continue;
        }
        double t0 = (ob.p0[k] - o[k]) / d[k];
        double t1 = (ob.p1[k] - o[k]) / d[k];
        if (t0 > t1) std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
      }
      if (t_near > t_far) return kInf;
      take(t_near, t_min, t_max, &best);
      if (best == kInf) take(t_far, t_min, t_max, &best);
      return best;
    }
  }
  return kInf;
}

double signed_distance(const Obstacle& ob, const Vec3& p) {
  switch (ob.kind) {
    case ObstacleKind::kCylinder: {
      // sqrt, not std::hypot: hypot's overflow care was a third of a table run's world generation.
      const double ex = p.x() - ob.p0.x(), ey = p.y() - ob.p0.y();
      const double dr = std::sqrt(ex * ex + ey * ey) - ob.radius;
      const double dz = std::max(ob.p0.z() - p.z(), p.z() - ob.p1.z());
      if (dr <= 0.0 && dz <= 0.0) return std::max(dr, dz);
      const double a = std::max(dr, 0.0);
      const double b = std::max(dz, 0.0);
      return std::sqrt(a * a + b * b);
    }
    case ObstacleKind::kSphere:
      return (p - ob.p0).norm() - ob.radius;
    case ObstacleKind::kBox: {
      const Vec3 q = (ob.p0 - p).cwiseMax(p - ob.p1);
      const double outside = q.cwiseMax(0.0).norm();
      const double inside = std::min(q.maxCoeff(), 0.0);
      return outside + inside;
    }
  }
  return kInf;
}

// ---- world ---------------------------------------------------------------------------------------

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
      for (long x = x0; x <= x1; ++x) cell_items_[fill[static_cast<std::size_t>(y * nx_ + x)]++] = static_cast<std::uint32_t>(i);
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

// ---- JSON ----------------------------------------------------------------------------------------

namespace {
using Json = nlohmann::ordered_json;

Json vec(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

// Typed reads of one JSON object's fields, for from_json. A missing key keeps the caller's default;
// a present one must have the expected type (numbers finite), else the first error is kept, naming
// the field. Nothing here throws (nlohmann's get<T>() would on a mismatch, and its number
// conversions are undefined out of range).
class Fields {
 public:
  Fields(const Json& obj, std::string where, std::string& err) : obj_(obj), where_(std::move(where)), err_(err) {}

  const Json* get(const char* key) const {
    if (!err_.empty() || !obj_.is_object()) return nullptr;
    const auto it = obj_.find(key);
    return it == obj_.end() ? nullptr : &*it;
  }
  bool fail(const char* key, const char* why) {
    if (err_.empty()) err_ = where_ + key + ": " + why;
    return false;
  }
  void number(const char* key, double& v, double lo = -kInf, double hi = kInf) {
    if (const Json* j = get(key)) {
      if (!j->is_number()) return (void)fail(key, "must be a number");
      const double d = j->get<double>();
      if (!std::isfinite(d)) return (void)fail(key, "must be finite");
      if (d < lo || d > hi) return (void)fail(key, "out of range");
      v = d;
    }
  }
  void unsigned_integer(const char* key, std::uint64_t& v) {
    if (const Json* j = get(key)) {
      if (!j->is_number_unsigned()) return (void)fail(key, "must be an integer >= 0");
      v = j->get<std::uint64_t>();
    }
  }
  void boolean(const char* key, bool& v) {
    if (const Json* j = get(key)) {
      if (!j->is_boolean()) return (void)fail(key, "must be true or false");
      v = j->get<bool>();
    }
  }
  void string(const char* key, std::string& v) {
    if (const Json* j = get(key)) {
      if (!j->is_string()) return (void)fail(key, "must be a string");
      v = j->get<std::string>();
    }
  }
  /// An array of `n` finite numbers into out[0..n).
  bool numbers(const char* key, double* out, std::size_t n, bool required) {
    const Json* j = get(key);
    if (j == nullptr) return !required ? err_.empty() : fail(key, "missing");
    if (!j->is_array() || j->size() != n) return fail(key, n == 3 ? "must be [x, y, z]" : "must be a pair of numbers");
    for (std::size_t k = 0; k < n; ++k) {
      if (!(*j)[k].is_number() || !std::isfinite((*j)[k].get<double>())) return fail(key, "must hold finite numbers");
      out[k] = (*j)[k].get<double>();
    }
    return true;
  }
  bool vec3(const char* key, Vec3& v, bool required = false) {
    double d[3];
    if (!numbers(key, d, 3, required)) return false;
    if (get(key) != nullptr) v = Vec3(d[0], d[1], d[2]);
    return true;
  }
  /// The field as an object or an array (nullptr when missing or of another type, the latter an error).
  const Json* object(const char* key) { return typed(key, &Json::is_object, "must be an object"); }
  const Json* array(const char* key) { return typed(key, &Json::is_array, "must be an array"); }

 private:
  const Json* typed(const char* key, bool (Json::*is)() const noexcept, const char* why) {
    const Json* j = get(key);
    if (j != nullptr && !(j->*is)()) {
      fail(key, why);
      return nullptr;
    }
    return j;
  }
  const Json& obj_;
  std::string where_;
  std::string& err_;
};

// Generator parameters are kept as text and dumped again (recursively): bound their nesting.
bool nesting_within(const Json& j, int depth) {
  if (!j.is_structured()) return true;
  if (depth == 0) return false;
  for (const Json& e : j)
    if (!nesting_within(e, depth - 1)) return false;
  return true;
}
constexpr int kMaxParamsDepth = 32;
constexpr double kMaxReflectivity = 255.0;  // Livox scale
}  // namespace

std::string World::to_json() const {
  Json j;
  j["format"] = "irbl-world";
  j["version"] = 1;
  j["generator"] = generator;
  j["seed"] = seed;
  Json params = Json::parse(params_json.empty() ? std::string("{}") : params_json, nullptr, false);
  j["params"] = params.is_discarded() ? Json::object() : params;
  j["ground"] = {{"enabled", ground_enabled_}, {"z", ground_z_}, {"reflectivity", ground_reflectivity}};
  Json t;
  if (std::isfinite(tau.value)) t["value"] = tau.value; else t["value"] = nullptr;
  t["delta"] = tau.delta;
  t["trials"] = tau.trials;
  t["seed"] = tau.seed;
  t["cap"] = tau.cap;
  t["region"] = {{"lo", vec(tau.region_lo)}, {"hi", vec(tau.region_hi)}, {"disc_radius", tau.disc_radius}};
  t["method"] = tau.method;
  j["tau"] = t;
  Json robots = Json::array();
  for (const RobotTask& r : tasks_) robots.push_back({{"start", vec(r.start)}, {"goal", vec(r.goal)}});
  j["robots"] = robots;
  Json obs = Json::array();
  for (const Obstacle& ob : obstacles_) {
    Json o;
    switch (ob.kind) {
      case ObstacleKind::kCylinder:
        o["type"] = "cylinder";
        o["center"] = Json::array({ob.p0.x(), ob.p0.y()});
        o["z"] = Json::array({ob.p0.z(), ob.p1.z()});
        o["radius"] = ob.radius;
        break;
      case ObstacleKind::kSphere:
        o["type"] = "sphere";
        o["center"] = vec(ob.p0);
        o["radius"] = ob.radius;
        break;
      case ObstacleKind::kBox:
        o["type"] = "box";
        o["min"] = vec(ob.p0);
        o["max"] = vec(ob.p1);
        break;
    }
    o["reflectivity"] = ob.reflectivity;
    obs.push_back(o);
  }
  j["obstacles"] = obs;
  return j.dump(1);
}

bool World::from_json(const std::string& text, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail("not a JSON object");
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string() || format->get<std::string>() != "irbl-world") {
    return fail("format is not irbl-world");
  }
  const auto version = j.find("version");
  if (version == j.end() || !version->is_number_integer() || version->get<std::int64_t>() != 1) {
    return fail("unsupported version");
  }
  World w;
  std::string err;
  Fields top(j, "", err);
  top.string("generator", w.generator);
  top.unsigned_integer("seed", w.seed);
  if (const Json* p = top.get("params")) {
    if (!nesting_within(*p, kMaxParamsDepth)) return fail("params: nested deeper than 32 levels");
    w.params_json = p->dump();
  }
  if (const Json* g = top.object("ground")) {
    Fields f(*g, "ground.", err);
    bool enabled = true;
    double z = 0.0;
    f.boolean("enabled", enabled);
    f.number("z", z);
    f.number("reflectivity", w.ground_reflectivity, 0.0, kMaxReflectivity);
    w.set_ground(enabled, z);
  }
  if (const Json* t = top.object("tau")) {
    Fields f(*t, "tau.", err);
    const Json* value = f.get("value");
    if (value != nullptr && !value->is_null()) f.number("value", w.tau.value);  // null: not measured
    f.number("delta", w.tau.delta);
    f.unsigned_integer("trials", w.tau.trials);
    f.unsigned_integer("seed", w.tau.seed);
    f.number("cap", w.tau.cap);
    f.string("method", w.tau.method);
    if (const Json* r = f.object("region")) {
      Fields rf(*r, "tau.region.", err);
      rf.vec3("lo", w.tau.region_lo);
      rf.vec3("hi", w.tau.region_hi);
      rf.number("disc_radius", w.tau.disc_radius);
    }
  }
  if (const Json* robots = top.array("robots")) {
    for (std::size_t i = 0; i < robots->size() && err.empty(); ++i) {
      const Json& r = (*robots)[i];
      if (!r.is_object()) return fail("robot without start/goal");
      Fields f(r, "robots[" + std::to_string(i) + "].", err);
      RobotTask task;
      if (!f.vec3("start", task.start, true) || !f.vec3("goal", task.goal, true)) break;
      w.tasks_.push_back(task);
    }
  }
  if (const Json* obstacles = top.array("obstacles")) {
    for (std::size_t i = 0; i < obstacles->size() && err.empty(); ++i) {
      const Json& o = (*obstacles)[i];
      const std::string where = "obstacles[" + std::to_string(i) + "]";
      if (!o.is_object()) return fail(where + ": must be an object");
      Fields f(o, where + ".", err);
      std::string type;
      double refl = 30.0, radius = 0.0;
      f.string("type", type);
      f.number("reflectivity", refl, 0.0, kMaxReflectivity);
      f.number("radius", radius, 0.0);
      if (!err.empty()) break;
      if (type == "cylinder") {
        double c[2], z[2];
        if (f.numbers("center", c, 2, true) && f.numbers("z", z, 2, true))
          w.add(Obstacle::cylinder(c[0], c[1], z[0], z[1], radius, refl));
      } else if (type == "sphere") {
        Vec3 c;
        if (f.vec3("center", c, true)) w.add(Obstacle::sphere(c, radius, refl));
      } else if (type == "box") {
        Vec3 lo, hi;
        if (f.vec3("min", lo, true) && f.vec3("max", hi, true)) w.add(Obstacle::box(lo, hi, refl));
      } else {
        return fail("unknown obstacle type '" + type + "'");
      }
    }
  }
  if (!err.empty()) return fail(err);
  if (!w.build_index(cell_)) {
    return fail("obstacles too large or too far apart to index (more than " + std::to_string(kMaxIndexCells) +
                " grid cells or " + std::to_string(kMaxIndexEntries) + " entries)");
  }
  *this = std::move(w);
  return true;
}

bool World::save(const std::string& path, std::string* error) const {
  std::ofstream f(path);
  if (!f) {
    if (error) *error = "cannot open " + path;
    return false;
  }
  f << to_json() << '\n';
  return static_cast<bool>(f);
}

bool World::load(const std::string& path, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    if (error) *error = "cannot open " + path;
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return from_json(ss.str(), error);
}

}  // namespace irbl::hal::sim
