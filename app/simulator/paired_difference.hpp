#pragma once
// Paired comparison of two configurations run on the same seeds: the mean of the per-seed
// differences (variant - base) with a percentile-bootstrap 95 % interval (Efron & Tibshirani 1993,
// ch. 13: resample the pairs with replacement, take the 2.5 and 97.5 percentiles of the resampled
// means). Pairs, not two independent means: a seed's world and noise are shared by both runs, so
// the seed-to-seed spread (large in the forest tables) cancels out of the difference.
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbl::sim {

struct PairedDifference {
  std::size_t n = 0;  ///< pairs used (both values finite)
  double mean = 0.0;  ///< NaN when n == 0
  double lo = 0.0;    ///< bootstrap 95 % interval of the mean
  double hi = 0.0;
};

/// `base` and `variant` are parallel (element k: seed k); pairs with a non-finite member are
/// skipped. `resamples` bootstrap draws from a fixed-seed generator (deterministic output).
[[nodiscard]] PairedDifference paired_difference(std::span<const double> base, std::span<const double> variant,
                                                 std::size_t resamples = 4000, std::uint64_t seed = 1);

}  // namespace irbl::sim
