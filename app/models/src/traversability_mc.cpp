#include "irbl/models/traversability_mc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "irbl/models/sim_rng.hpp"

namespace irbl::models {

double free_travel_distance(const World& world, const Vec3& p, const Vec3& u, double delta, double cap,
                            bool include_ground, double contact_tol) {
  double t = 0.0;
  // Sphere tracing: the exact distance field says how far the sphere can move without contact.
  for (int it = 0; it < 100000; ++it) {
    const Vec3 q = p + t * u;
    double clearance = world.distance(q, cap - t + delta + 1.0) - delta;
    if (include_ground && world.ground_enabled()) clearance = std::min(clearance, q.z() - world.ground_z() - delta);
    if (clearance <= contact_tol) return t;
    t += clearance;
    if (t >= cap) return cap;
  }
  return t;
}

namespace {

// Distance along unit u from p (inside) to where the point leaves the region (box, and disc when set).
double region_exit_distance(const TauConfig& cfg, const Vec3& p, const Vec3& u) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (u[a] > 0.0) t = std::min(t, (cfg.region_hi[a] - p[a]) / u[a]);
    if (u[a] < 0.0) t = std::min(t, (cfg.region_lo[a] - p[a]) / u[a]);
  }
  if (cfg.region_disc_radius > 0.0) {
    // |q + s v| = R in x-y, q = p - centre: the positive root.
    const Vec3 c = 0.5 * (cfg.region_lo + cfg.region_hi);
    const double qx = p.x() - c.x(), qy = p.y() - c.y();
    const double a = u.x() * u.x() + u.y() * u.y();
    if (a > 0.0) {
      const double b = qx * u.x() + qy * u.y();
      const double cc = qx * qx + qy * qy - cfg.region_disc_radius * cfg.region_disc_radius;
      const double disc = b * b - a * cc;
      t = std::min(t, disc > 0.0 ? (-b + std::sqrt(disc)) / a : 0.0);
    }
  }
  return std::max(t, 0.0);
}

}  // namespace

TauResult estimate_traversability(const World& world, const TauConfig& cfg) {
  TauResult r;
  SimRng rng(cfg.seed);
  const bool use_ground = !cfg.planar;
  double sum = 0.0;
  double sum2 = 0.0;
  for (std::uint64_t n = 0; n < cfg.trials; ++n) {
    Vec3 p;
    bool found = false;
    for (int attempt = 0; attempt < 10000; ++attempt) {
      p = Vec3(rng.uniform(cfg.region_lo.x(), cfg.region_hi.x()), rng.uniform(cfg.region_lo.y(), cfg.region_hi.y()),
               rng.uniform(cfg.region_lo.z(), cfg.region_hi.z()));
      if (cfg.region_disc_radius > 0.0) {
        const Vec3 c = 0.5 * (cfg.region_lo + cfg.region_hi);
        if (std::hypot(p.x() - c.x(), p.y() - c.y()) > cfg.region_disc_radius) continue;  // not a rejected start
      }
      const bool above_ground = !world.ground_enabled() || p.z() - world.ground_z() >= cfg.delta;
      if (above_ground && world.distance(p, cfg.delta + 1.0) >= cfg.delta) {
        found = true;
        break;
      }
      ++r.rejected_starts;
    }
    if (!found) return r;
    Vec3 u;
    if (cfg.planar) {
      const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
      u = Vec3(std::cos(a), std::sin(a), 0.0);
    } else {
      const double z = rng.uniform(-1.0, 1.0);
      const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
      u = Vec3(s * std::cos(a), s * std::sin(a), z);
    }
    const double limit = cfg.censor_at_region_edge ? std::min(cfg.cap, region_exit_distance(cfg, p, u)) : cfg.cap;
    const double d = free_travel_distance(world, p, u, cfg.delta, limit, use_ground, cfg.contact_tol);
    if (d < limit) ++r.contacts;
    sum += d;
    sum2 += d * d;
    ++r.trials;
  }
  if (r.trials == 0) return r;
  const double n = static_cast<double>(r.trials);
  r.ok = true;
  if (cfg.censor_at_region_edge) {
    const auto k = static_cast<double>(r.contacts);
    r.tau = r.contacts > 0 ? sum / k : std::numeric_limits<double>::infinity();
    r.std_error = r.contacts > 0 ? r.tau / std::sqrt(k) : std::numeric_limits<double>::infinity();
    return r;
  }
  r.tau = sum / n;
  const double var = std::max(0.0, sum2 / n - r.tau * r.tau);
  r.std_error = std::sqrt(var / n);
  r.ok = true;
  return r;
}

void record_tau(World* world, const TauConfig& cfg, const TauResult& r) {
  world->tau.value = r.ok && std::isfinite(r.tau) ? r.tau : std::numeric_limits<double>::quiet_NaN();
  world->tau.delta = cfg.delta;
  world->tau.trials = r.trials;
  world->tau.seed = cfg.seed;
  world->tau.cap = cfg.cap;
  world->tau.region_lo = cfg.region_lo;
  world->tau.region_hi = cfg.region_hi;
  world->tau.disc_radius = cfg.region_disc_radius;
  world->tau.method = std::string(cfg.planar ? "hal-sim-montecarlo-planar" : "hal-sim-montecarlo-3d") +
                      (cfg.censor_at_region_edge ? "-censored" : "");
}

}  // namespace irbl::models
