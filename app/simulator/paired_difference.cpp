#include "paired_difference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace irbl::sim {

PairedDifference paired_difference(std::span<const double> base, std::span<const double> variant, std::size_t resamples,
                                   std::uint64_t seed) {
  PairedDifference r;
  std::vector<double> d;
  const std::size_t n = std::min(base.size(), variant.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isfinite(base[k]) && std::isfinite(variant[k])) d.push_back(variant[k] - base[k]);
  }
  r.n = d.size();
  if (d.empty()) {
    r.mean = r.lo = r.hi = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  double sum = 0.0;
  for (const double x : d) sum += x;
  r.mean = sum / static_cast<double>(d.size());
  if (d.size() == 1 || resamples == 0) {
    r.lo = r.hi = r.mean;
    return r;
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, d.size() - 1);
  std::vector<double> means(resamples);
  for (double& m : means) {
    double s = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) s += d[pick(rng)];
    m = s / static_cast<double>(d.size());
  }
  std::sort(means.begin(), means.end());
  const auto at = [&](double q) {
    const double pos = q * static_cast<double>(means.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(pos));
    const std::size_t j = std::min(i + 1, means.size() - 1);
    return means[i] + (pos - static_cast<double>(i)) * (means[j] - means[i]);
  };
  r.lo = at(0.025);
  r.hi = at(0.975);
  return r;
}

}  // namespace irbl::sim
