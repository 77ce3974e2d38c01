#include "irbl/dronecan/float16.hpp"

#include <bit>

namespace irbl::dronecan {

namespace {
constexpr std::uint32_t kMaxFinite = 0x7BFFU;  // 65504, the largest finite half
}  // namespace

std::uint16_t float_to_half(float f) {
  const auto x = std::bit_cast<std::uint32_t>(f);
  const auto sign = static_cast<std::uint32_t>((x >> 16) & 0x8000U);
  const std::uint32_t exp = (x >> 23) & 0xFFU;
  const std::uint32_t mant = x & 0x7F'FFFFU;
  if (exp == 0xFFU) {  // inf stays inf; NaN stays a quiet NaN
    return static_cast<std::uint16_t>(sign | 0x7C00U | (mant != 0 ? (0x200U | (mant >> 13)) : 0U));
  }
  const int e = static_cast<int>(exp) - 127 + 15;
  // DSDL's default (saturated) cast: a finite value beyond the largest half becomes +-65504.
  if (e >= 31) return static_cast<std::uint16_t>(sign | kMaxFinite);
  if (e <= 0) {
    // Subnormal half (or zero): shift the full significand, round to nearest even.
    if (e < -10) return static_cast<std::uint16_t>(sign);
    const std::uint32_t m = mant | 0x80'0000U;
    const auto shift = static_cast<unsigned>(14 - e);  // 14..24
    std::uint32_t h = m >> shift;
    const std::uint32_t rem = m & ((1U << shift) - 1U);
    const std::uint32_t half = 1U << (shift - 1U);
    if (rem > half || (rem == half && (h & 1U) != 0)) ++h;  // may carry into the smallest normal
    return static_cast<std::uint16_t>(sign | h);
  }
  std::uint32_t h = (static_cast<std::uint32_t>(e) << 10) | (mant >> 13);
  const std::uint32_t rem = mant & 0x1FFFU;
  if (rem > 0x1000U || (rem == 0x1000U && (h & 1U) != 0)) ++h;
  if (h > kMaxFinite) h = kMaxFinite;  // a rounding carry into exponent 31 saturates too
  return static_cast<std::uint16_t>(sign | h);
}

float half_to_float(std::uint16_t h) {
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000U) << 16;
  const std::uint32_t exp = (h >> 10) & 0x1FU;
  const std::uint32_t mant = h & 0x3FFU;
  if (exp == 0) {
    const float v = static_cast<float>(mant) * 5.9604644775390625e-8F;  // mant * 2^-24, exact
    return sign != 0 ? -v : v;
  }
  if (exp == 31) return std::bit_cast<float>(sign | 0x7F80'0000U | (mant << 13));
  return std::bit_cast<float>(sign | ((exp + 112U) << 23) | (mant << 13));
}

}  // namespace irbl::dronecan
