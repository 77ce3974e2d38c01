#pragma once
// Deterministic random numbers for the simulator: the core's xoshiro256** (seeded by splitmix64)
// plus Box-Muller normals, so a seed gives the same world, scan and noise on every compiler
// and standard library: std::normal_distribution differs between libstdc++ and libc++.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "irbl/map/random.hpp"

namespace irbl::models {

class SimRng {
 public:
  explicit SimRng(std::uint64_t seed = 1) : gen_(seed) {}
  void reseed(std::uint64_t seed) {
    gen_ = map::Xoshiro256(seed);
    has_spare_ = false;
  }
  /// The core's xoshiro256** (the same stream the map module's tau draws from one seed).
  std::uint64_t next_u64() { return gen_.next(); }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return gen_.uniform(); }
  double uniform(double lo, double hi) { return gen_.uniform(lo, hi); }
  /// Standard normal (Box-Muller, pairs cached).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  map::Xoshiro256 gen_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace irbl::models
