#include "irbl/hal/sim/traversability_mc.hpp"

#include <cmath>
#include <numbers>

#include "irbl/hal/sim/sim_rng.hpp"

namespace irbl::hal::sim {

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
    const double d = free_travel_distance(world, p, u, cfg.delta, cfg.cap, use_ground, cfg.contact_tol);
    sum += d;
    sum2 += d * d;
    ++r.trials;
  }
  if (r.trials == 0) return r;
  const double n = static_cast<double>(r.trials);
  r.tau = sum / n;
  const double var = std::max(0.0, sum2 / n - r.tau * r.tau);
  r.std_error = std::sqrt(var / n);
  r.ok = true;
  return r;
}

void record_tau(World* world, const TauConfig& cfg, const TauResult& r) {
  world->tau.value = r.ok ? r.tau : std::numeric_limits<double>::quiet_NaN();
  world->tau.delta = cfg.delta;
  world->tau.trials = r.trials;
  world->tau.seed = cfg.seed;
  world->tau.cap = cfg.cap;
  world->tau.region_lo = cfg.region_lo;
  world->tau.region_hi = cfg.region_hi;
  world->tau.disc_radius = cfg.region_disc_radius;
  world->tau.method = cfg.planar ? "hal-sim-montecarlo-planar" : "hal-sim-montecarlo-3d";
}

}  // namespace irbl::hal::sim
