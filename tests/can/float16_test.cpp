// float16 conversion against brute force: every one of the 65,536 halves round-trips, and
// float -> half agrees with an exhaustive nearest-value search (ties to even) over the finite halves,
// and out-of-range values follow DSDL's saturated cast.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "irbl/dronecan/float16.hpp"

namespace irbl::dronecan {
namespace {

TEST(Float16, EveryHalfRoundTrips) {
  for (std::uint32_t h = 0; h <= 0xFFFF; ++h) {
    const float f = half_to_float(static_cast<std::uint16_t>(h));
    const bool nan = ((h >> 10) & 0x1F) == 0x1F && (h & 0x3FF) != 0;
    if (nan) {
      EXPECT_TRUE(std::isnan(f)) << h;
      EXPECT_TRUE(std::isnan(half_to_float(float_to_half(f))));
    } else {
      EXPECT_EQ(float_to_half(f), h) << std::hex << h;
    }
  }
}

TEST(Float16, KnownValues) {  // IEEE 754 binary16 reference values
  EXPECT_EQ(float_to_half(1.0F), 0x3C00);
  EXPECT_EQ(float_to_half(-2.0F), 0xC000);
  EXPECT_EQ(float_to_half(std::ldexp(1.0F, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float_to_half(std::ldexp(1.0F, -25)), 0x0000);  // tie -> even (zero)
  EXPECT_EQ(float_to_half(std::ldexp(3.0F, -26)), 0x0001);  // above the tie
  EXPECT_EQ(float_to_half(-0.0F), 0x8000);
  EXPECT_EQ(float_to_half(std::ldexp(1.0F, -14)), 0x0400);  // smallest normal
  const std::uint16_t nan = float_to_half(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(nan & 0x7C00, 0x7C00);
  EXPECT_NE(nan & 0x3FF, 0);
}

// DSDL's default cast mode is saturated: a finite value beyond the range becomes the largest finite
// half of its sign; only infinity encodes as infinity, and NaN stays NaN.
TEST(Float16, SaturatedCast) {
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(float_to_half(65504.0F), 0x7BFF);   // largest finite
  EXPECT_EQ(float_to_half(65519.0F), 0x7BFF);   // below the rounding midpoint
  EXPECT_EQ(float_to_half(65520.0F), 0x7BFF);   // the midpoint IEEE rounds to infinity: saturates
  EXPECT_EQ(float_to_half(1e6F), 0x7BFF);
  EXPECT_EQ(float_to_half(-1e6F), 0xFBFF);
  EXPECT_EQ(float_to_half(-65520.0F), 0xFBFF);
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::max()), 0x7BFF);
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::lowest()), 0xFBFF);
  EXPECT_EQ(float_to_half(inf), 0x7C00);
  EXPECT_EQ(float_to_half(-inf), 0xFC00);
  const std::uint16_t nan = float_to_half(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(nan & 0x7C00, 0x7C00);
  EXPECT_NE(nan & 0x3FF, 0);
  EXPECT_TRUE(std::isnan(half_to_float(nan)));
}

// Positive finite halves 0x0000..0x7BFF are ordered by value: binary search for the nearest.
std::uint16_t nearest_half_brute(float f) {
  const double x = std::fabs(static_cast<double>(f));
  const std::uint16_t sign = std::signbit(f) ? 0x8000 : 0;
  const double max_finite = 65504.0;
  if (x >= max_finite) return static_cast<std::uint16_t>(sign | 0x7BFF);  // saturated cast
  std::uint32_t lo = 0, hi = 0x7BFF;
  while (hi - lo > 1) {
    const std::uint32_t mid = (lo + hi) / 2;
    if (static_cast<double>(half_to_float(static_cast<std::uint16_t>(mid))) <= x) lo = mid; else hi = mid;
  }
  const double dl = x - static_cast<double>(half_to_float(static_cast<std::uint16_t>(lo)));
  const double dh = static_cast<double>(half_to_float(static_cast<std::uint16_t>(hi))) - x;
  std::uint32_t pick = dl < dh ? lo : (dh < dl ? hi : ((lo & 1U) == 0 ? lo : hi));
  if (dl == 0) pick = lo;
  return static_cast<std::uint16_t>(sign | pick);
}

TEST(Float16, MatchesNearestSearch) {
  std::uint64_t s = 0x9E3779B97F4A7C15ULL;
  for (int i = 0; i < 20000; ++i) {
    s ^= s << 13; s ^= s >> 7; s ^= s << 17;
    // Random bit patterns restricted to the half range and just beyond (|x| < 2^17).
    const auto exp = static_cast<std::uint32_t>(127 - 30 + (s % 48));
    const auto bits = static_cast<std::uint32_t>(((s >> 8) & 0x807F'FFFFU) | (exp << 23));
    const float f = std::bit_cast<float>(bits);
    ASSERT_EQ(float_to_half(f), nearest_half_brute(f)) << f;
    // Exact midpoints between neighbouring halves (the tie-to-even cases).
    const auto h = static_cast<std::uint16_t>((s >> 20) % 0x7BFF);
    const float mid = static_cast<float>(
        (static_cast<double>(half_to_float(h)) + static_cast<double>(half_to_float(static_cast<std::uint16_t>(h + 1)))) / 2);
    ASSERT_EQ(float_to_half(mid), (h & 1U) == 0 ? h : h + 1) << h;
  }
}

}  // namespace
}  // namespace irbl::dronecan
