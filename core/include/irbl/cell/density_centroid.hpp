#pragma once
// The density centroid of sec. III step iii, c_B = sum q psi(q) / sum psi(q), with
// psi(q) = exp(-||q - p_bar|| / beta) (eq. 4), over the samples of B.
//
// psi only reweights the samples (implementation-notes.md): the distances r_q = ||q - p_bar|| are
// computed once per p_bar into a SampleDistances buffer, and every centroid for another beta (the
// beta_min trials of eq. 6) is one pass of exp + multiply-adds over that buffer. Weights are taken
// relative to the nearest sample (exp(-(r_q - r_min)/beta)), which cancels in the ratio and keeps
// the sums finite for any beta > 0.
#include <array>
#include <cstddef>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

/// ||q - target|| for each sample, in fixed memory.
class SampleDistances {
 public:
  void compute(std::span<const Vec3> samples, const Vec3& target);
  [[nodiscard]] std::span<const double> values() const { return {r_.data(), size_}; }
  [[nodiscard]] double min() const { return r_min_; }
  [[nodiscard]] const Vec3& target() const { return target_; }

 private:
  std::array<double, cap::kMaxCellSamples> r_{};
  std::size_t size_ = 0;
  double r_min_ = 0.0;
  Vec3 target_ = Vec3::Zero();
};

/// c_B for density scale beta (> 0) over `samples` with precomputed distances. Returns the plain
/// mean when beta is not finite/positive (never NaN for a non-empty sample set); p-free.
[[nodiscard]] Vec3 density_centroid(std::span<const Vec3> samples, const SampleDistances& dist, double beta);

}  // namespace irbl::cell
