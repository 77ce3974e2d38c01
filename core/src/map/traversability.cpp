#include "irbl/map/traversability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "irbl/map/random.hpp"
#include "irbl/map/voxel_key.hpp"

namespace irbl::map {

double box_exit_distance(const Vec3& lo, const Vec3& hi, const Vec3& p, const Vec3& dir, double delta) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) t = std::min(t, (hi[a] - delta - p[a]) / dir[a]);
    if (dir[a] < 0.0) t = std::min(t, (lo[a] + delta - p[a]) / dir[a]);
  }
  return std::max(t, 0.0);
}

TraversabilityResult traversability(const TravelWorld& world, const TraversabilityConfig& cfg) {
  TraversabilityResult r;
  const Vec3 lo = cfg.region_min;
  const Vec3 hi = cfg.region_max;
  if (!all_finite(lo) || !all_finite(hi) || !((hi - lo).minCoeff() > 0.0) || !std::isfinite(cfg.delta) ||
      !(cfg.delta >= 0.0) || cfg.trials == 0 || !std::isfinite(cfg.max_travel) || !(cfg.max_travel > 0.0) ||
      cfg.max_start_attempts == 0) {
    return r;
  }
  const bool censored = cfg.estimator == TauEstimator::kCensoredAtRegion;
  const bool walls = cfg.region_is_boundary && !censored;
  if (walls && !((hi - lo).minCoeff() > 2.0 * cfg.delta)) return r;
  Xoshiro256 rng(cfg.seed);
  // Welford mean / variance.
  double mean = 0.0;
  double m2 = 0.0;
  double sum = 0.0;
  for (std::size_t l = 0; l < cfg.trials; ++l) {
    Vec3 p;
    bool found = false;
    for (std::size_t attempt = 0; attempt < cfg.max_start_attempts; ++attempt) {
      p = Vec3(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), rng.uniform(lo.z(), hi.z()));
      const bool inside = !walls ||
                          ((p - lo).minCoeff() >= cfg.delta && (hi - p).minCoeff() >= cfg.delta);
      if (inside && world.sphere_free(p, cfg.delta)) {
        found = true;
        break;
      }
      ++r.rejected_starts;
    }
    if (!found) {
      r.status = TraversabilityStatus::kNoFreeStart;
      return r;
    }
    Vec3 dir;
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    if (cfg.directions == DirectionSampling::kSphere) {
      const double z = 2.0 * rng.uniform() - 1.0;
      const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
      dir = Vec3(s * std::cos(phi), s * std::sin(phi), z);
    } else {
      dir = Vec3(std::cos(phi), std::sin(phi), 0.0);
    }
    double cap = cfg.max_travel;
    if (walls) cap = std::min(cap, box_exit_distance(lo, hi, p, dir, cfg.delta));
    // Censored: the trial ends where the centre leaves the field, without a contact.
    const double limit = censored ? std::min(cap, box_exit_distance(lo, hi, p, dir, 0.0)) : cap;
    double d = world.free_travel(p, dir, cfg.delta, limit);
    d = std::clamp(std::isfinite(d) ? d : 0.0, 0.0, limit);
    if (d >= cfg.max_travel) ++r.capped;
    // A wall counts as a contact (the sample mean's reading of the region as the world's extent).
    if (d < limit || (walls && limit < cfg.max_travel)) ++r.contacts;
    sum += d;
    ++r.trials;
    const double delta_mean = d - mean;
    mean += delta_mean / static_cast<double>(r.trials);
    m2 += delta_mean * (d - mean);
  }
  r.status = TraversabilityStatus::kOk;
  if (censored) {
    const auto k = static_cast<double>(r.contacts);
    r.tau = r.contacts > 0 ? sum / k : std::numeric_limits<double>::infinity();
    r.std_error = r.contacts > 0 ? r.tau / std::sqrt(k) : std::numeric_limits<double>::infinity();
    return r;
  }
  r.tau = mean;
  r.std_error = r.trials > 1 ? std::sqrt(m2 / static_cast<double>(r.trials - 1) / static_cast<double>(r.trials)) : 0.0;
  return r;
}

}  // namespace irbl::map
