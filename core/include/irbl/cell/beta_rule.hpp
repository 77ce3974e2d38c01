#pragma once
// The spreading factor beta of eq. (4): its rule (eq. 5) and its lower bound beta_min (eq. 6).
#include <cstdint>
#include <span>

#include "irbl/cell/cell_region.hpp"
#include "irbl/cell/density_centroid.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

/// Condition of the first case of eq. (5): ||c_B - p|| < d1 and ||c_B - c_S|| > d2 (the robot is
/// blocked while S's centroid lies elsewhere): beta decays to 0, otherwise it relaxes to beta^D.
[[nodiscard]] bool beta_decay_active(const Vec3& p, const Vec3& c_b, const Vec3& c_s, double d1, double d2);

/// One cell period of eq. (5), integrated exactly: beta_dot = -k (beta - target) gives
/// beta(t + dt) = target + (beta - target) exp(-k dt), target = 0 (decay) or beta^D.
[[nodiscard]] double advance_beta(double beta, bool decay, double beta_d, double k_beta, double dt);

struct BetaMinResult {
  double beta_min = 0.0;           ///< argmin over the bracket of (dist(c_B(beta), dB) - d_u)^2
  double boundary_distance = 0.0;  ///< dist(c_B(beta_min), dB)
  Vec3 centroid = Vec3::Zero();    ///< c_B(beta_min)
  std::uint32_t evaluations = 0;   ///< centroid evaluations (each one pass over the samples)
};

/// eq. (6) by a bounded golden-section search on log(beta) over [beta_lo, beta_hi], reusing the
/// cached samples and distances (no resampling). `iterations` golden steps shrink the log-bracket
/// by 0.618^iterations; the best evaluated point (ends included) is returned.
[[nodiscard]] BetaMinResult search_beta_min(std::span<const Vec3> samples, const SampleDistances& dist,
                                            const CellRegion& region, double d_u, double beta_lo, double beta_hi,
                                            std::uint32_t iterations);

}  // namespace irbl::cell
