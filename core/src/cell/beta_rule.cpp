#include "irbl/cell/beta_rule.hpp"

#include <cmath>

namespace irbl::cell {

bool beta_decay_active(const Vec3& p, const Vec3& c_b, const Vec3& c_s, double d1, double d2) {
  return (c_b - p).norm() < d1 && (c_b - c_s).norm() > d2;  // eq. (5), first case
}

double advance_beta(double beta, bool decay, double beta_d, double k_beta, double dt) {
  const double target = decay ? 0.0 : beta_d;
  return target + (beta - target) * std::exp(-k_beta * dt);
}

namespace {

struct Trial {
  double log_beta;
  double cost;
  double dist;
  Vec3 c;
};

Trial evaluate(std::span<const Vec3> samples, const SampleDistances& dist, const CellRegion& region, double d_u,
               double log_beta) {
  Trial t;
  t.log_beta = log_beta;
  t.c = density_centroid(samples, dist, std::exp(log_beta));
  t.dist = region.boundary_distance(t.c);
  t.cost = (t.dist - d_u) * (t.dist - d_u);  // eq. (6)
  return t;
}

}  // namespace

BetaMinResult search_beta_min(std::span<const Vec3> samples, const SampleDistances& dist, const CellRegion& region,
                              double d_u, double beta_lo, double beta_hi, std::uint32_t iterations) {
  constexpr double kInvPhi = 0.6180339887498949;
  double a = std::log(beta_lo);
  double b = std::log(beta_hi);
  Trial lo = evaluate(samples, dist, region, d_u, a);
  Trial hi = evaluate(samples, dist, region, d_u, b);
  Trial best = lo.cost <= hi.cost ? lo : hi;
  std::uint32_t evals = 2;
  Trial x1 = evaluate(samples, dist, region, d_u, b - kInvPhi * (b - a));
  Trial x2 = evaluate(samples, dist, region, d_u, a + kInvPhi * (b - a));
  evals += 2;
  for (std::uint32_t it = 0; it < iterations; ++it) {
    if (x1.cost < best.cost) best = x1;
    if (x2.cost < best.cost) best = x2;
    if (x1.cost <= x2.cost) {  // minimum in [a, x2]
      b = x2.log_beta;
      x2 = x1;
      x1 = evaluate(samples, dist, region, d_u, b - kInvPhi * (b - a));
    } else {  // minimum in [x1, b]
      a = x1.log_beta;
      x1 = x2;
      x2 = evaluate(samples, dist, region, d_u, a + kInvPhi * (b - a));
    }
    ++evals;
  }
  if (x1.cost < best.cost) best = x1;
  if (x2.cost < best.cost) best = x2;
  BetaMinResult r;
  r.beta_min = std::exp(best.log_beta);
  r.boundary_distance = best.dist;
  r.centroid = best.c;
  r.evaluations = evals;
  return r;
}

}  // namespace irbl::cell
