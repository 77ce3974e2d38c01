#include "irbl/models/ray_fan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace irbl::models {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A pseudo-angle of the direction (x, y) in [0, 4): monotonic in the true angle, no atan2 per ray.
double pseudo_angle(double x, double y) {
  if (y >= 0.0) return x >= 0.0 ? (x + y > 0.0 ? y / (x + y) : 0.0) : 1.0 + (-x) / (-x + y);
  return x <= 0.0 ? 2.0 + (-y) / (-x - y) : 3.0 + x / (x - y);
}

std::size_t bin_of(double pa) {
  const auto b = static_cast<std::size_t>(pa * (static_cast<double>(RayFan::kBins) / 4.0));
  return std::min(b, RayFan::kBins - 1);
}

// Padding of each obstacle's angular interval: far above the rounding of the angles (1e-15), far
// below a bin (1.4 degrees).
constexpr double kAnglePad = 1e-6;

}  // namespace

void RayFan::build(const World& world, const Vec3& origin, double reach) {
  origin_ = origin;
  reach_ = reach;
  binned_ = false;
  n_candidates_ = 0;
  n_items_ = 0;
  if (!world.indexed() || !origin.allFinite() || !(reach >= 0.0)) return;
  // The world index's x-y bounding circles (World::bounds(), the ones its raycast rejects with).
  const std::vector<World::Bound>& bounds = world.bounds();
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    const World::Bound& bd = bounds[i];
    if (bd.zlo > origin.z() + reach || bd.zhi < origin.z() - reach) continue;
    const double dist = std::hypot(bd.cx - origin.x(), bd.cy - origin.y());
    const double near = std::max(0.0, dist - bd.r);
    if (near > reach) continue;
    if (n_candidates_ == kMaxObstacles) return;  // does not fit: World::raycast serves this frame
    candidates_[n_candidates_++] = Candidate{near, bd.cx, bd.cy, bd.r, static_cast<std::uint32_t>(i)};
  }
  // Nearest first (index breaks ties: deterministic), so a bin's walk can stop early.
  std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(n_candidates_),
            [](const Candidate& x, const Candidate& y) {
              return x.near < y.near || (x.near == y.near && x.index < y.index);
            });
  // Each candidate's bins: the arc of directions under which its circle is seen from the origin.
  std::fill(bin_start_.begin(), bin_start_.end(), 0U);
  std::size_t total = 0;
  for (std::size_t c = 0; c < n_candidates_; ++c) {
    const Candidate& cd = candidates_[c];
    const double wx = cd.cx - origin.x(), wy = cd.cy - origin.y();
    const double dist = std::hypot(wx, wy);
    std::size_t first = 0, count = kBins;
    if (dist > cd.r) {
      const double half = std::asin(std::min(1.0, cd.r / dist)) + kAnglePad;
      if (half < 0.5 * std::numbers::pi) {
        const double theta = std::atan2(wy, wx);
        const std::size_t b1 = bin_of(pseudo_angle(std::cos(theta - half), std::sin(theta - half)));
        const std::size_t b2 = bin_of(pseudo_angle(std::cos(theta + half), std::sin(theta + half)));
        first = b1;
        count = (b2 + kBins - b1) % kBins + 1;
      }
    }
    first_bin_[c] = static_cast<std::uint8_t>(first);
    bin_count_[c] = static_cast<std::uint16_t>(count);
    for (std::size_t k = 0; k < count; ++k) ++bin_start_[(first + k) % kBins + 1];
    total += count;
    if (total > kMaxItems) return;
  }
  for (std::size_t k = 0; k < kBins; ++k) bin_start_[k + 1] += bin_start_[k];
  std::copy(bin_start_.begin(), bin_start_.end() - 1, fill_.begin());
  for (std::size_t c = 0; c < n_candidates_; ++c) {  // candidate order: each bin nearest first
    for (std::size_t k = 0; k < bin_count_[c]; ++k) {
      items_[fill_[(first_bin_[c] + k) % kBins]++] = static_cast<std::uint16_t>(c);
    }
  }
  n_items_ = total;
  binned_ = true;
}

double RayFan::raycast_obstacles(const World& world, const Vec3& d, double t_min, double t_max, int* which) const {
  *which = -2;
  if (n_candidates_ == 0) return kInf;
  const std::size_t b = bin_of(pseudo_angle(d.x(), d.y()));
  const Vec3& o = origin_;
  // sqrt, not hypot (glibc's is slow): hn only scales the conservative reject below.
  const double hn = std::sqrt(d.x() * d.x() + d.y() * d.y());
  const std::vector<Obstacle>& obs = world.obstacles();
  double best = kInf;
  int best_i = -2;
  for (std::uint32_t j = bin_start_[b]; j < bin_start_[b + 1]; ++j) {
    const Candidate& c = candidates_[items_[j]];
    if (c.near > std::min(t_max, best)) break;  // t >= x-y distance >= near for a unit d
    // The ray's x-y line must pass within the obstacle's bounding circle (as World::raycast).
    const double wx = c.cx - o.x(), wy = c.cy - o.y();
    if (std::abs(wx * d.y() - wy * d.x()) > c.r * hn) continue;
    const double t = intersect_ray(obs[c.index], o, d, t_min, std::min(t_max, best));
    if (t < best) {
      best = t;
      best_i = static_cast<int>(c.index);
    }
  }
  *which = best_i;
  return best;
}

RayHit RayFan::raycast(const World& world, const Vec3& d, double t_max, double t_min) const {
  if (!binned_ || t_max > reach_) return world.raycast(origin_, d, t_max, t_min);
  RayHit h;
  h.obstacle = -2;
  // The ground first (as World::raycast): it bounds the obstacle search.
  double t_ground = kInf;
  if (world.ground_enabled() && d.z() < 0.0) {
    const double tg = (world.ground_z() - origin_.z()) / d.z();
    if (tg > t_min && tg <= t_max) t_ground = tg;
  }
  int which = -2;
  const double t = raycast_obstacles(world, d, t_min, std::min(t_max, t_ground), &which);
  if (t < kInf) {
    h.t = t;
    h.obstacle = which;
    h.reflectivity = world.obstacles()[static_cast<std::size_t>(which)].reflectivity;
  }
  if (t_ground < h.t) {
    h.t = t_ground;
    h.obstacle = -1;
    h.reflectivity = world.ground_reflectivity;
  }
  return h;
}

}  // namespace irbl::models
