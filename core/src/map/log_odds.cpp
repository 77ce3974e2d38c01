#include "irbl/map/log_odds.hpp"

#include <cmath>

namespace irbl::map {
namespace {

bool to_fixed(double p, std::int8_t* out) {
  if (!(p > 0.0 && p < 1.0)) return false;
  const double l = std::round(std::log(p / (1.0 - p)) * kLogOddsScale);
  if (!(l > static_cast<double>(kUnknownLogOdds) && l <= 127.0)) return false;
  *out = static_cast<std::int8_t>(l);
  return true;
}

}  // namespace

bool quantize(const LogOddsParams& p, QuantizedLogOdds* out) {
  if (!(p.p_min < p.p_miss && p.p_miss < 0.5 && 0.5 < p.p_hit && p.p_hit < p.p_max)) return false;
  if (!(p.p_min <= p.p_occupied && p.p_occupied < p.p_max)) return false;
  QuantizedLogOdds q;
  if (!to_fixed(p.p_hit, &q.hit) || !to_fixed(p.p_miss, &q.miss) || !to_fixed(p.p_min, &q.min) ||
      !to_fixed(p.p_max, &q.max) || !to_fixed(p.p_occupied, &q.occupied_threshold)) {
    return false;
  }
  if (q.hit <= 0 || q.miss >= 0 || q.min >= q.occupied_threshold) return false;
  *out = q;
  return true;
}

double probability_of(std::int8_t l) {
  const double x = static_cast<double>(l) / kLogOddsScale;
  return 1.0 / (1.0 + std::exp(-x));
}

}  // namespace irbl::map
