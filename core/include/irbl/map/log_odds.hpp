#pragma once
// Log-odds occupancy in int8 fixed point (1/16 of a log-odds unit per step), as in OctoMap's
// update model: hit/miss increments, clamping to [l_min, l_max] so a voxel can change its mind,
// occupied when l > l_occ. INT8_MIN marks "never observed".
#include <cstdint>
#include <limits>

namespace irbl::map {

inline constexpr double kLogOddsScale = 16.0;  ///< int8 steps per log-odds unit: range +-7.9
inline constexpr std::int8_t kUnknownLogOdds = std::numeric_limits<std::int8_t>::min();

/// Probabilities of the sensor model (defaults: OctoMap's).
struct LogOddsParams {
  double p_hit = 0.7;
  double p_miss = 0.4;
  double p_min = 0.1192;   ///< clamping lower bound
  double p_max = 0.971;    ///< clamping upper bound
  double p_occupied = 0.5; ///< occupied when p > p_occupied
};

struct QuantizedLogOdds {
  std::int8_t hit = 14;
  std::int8_t miss = -6;
  std::int8_t min = -32;
  std::int8_t max = 56;
  std::int8_t occupied_threshold = 0;
};

/// Converts to fixed point. False (out untouched) when a probability is outside (0, 1), the
/// ordering p_min < p_miss < 0.5 < p_hit < p_max or p_min <= p_occupied < p_max is broken, or a
/// value does not fit the int8 range.
[[nodiscard]] bool quantize(const LogOddsParams& p, QuantizedLogOdds* out);

/// Probability of a quantized log-odds value (for tests and tools).
[[nodiscard]] double probability_of(std::int8_t l);

}  // namespace irbl::map
