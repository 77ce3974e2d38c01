// CRC-32 and CRC-16/CCITT-FALSE against their published check values (fact sheet A2b) and a
// bitwise reference implementation written here from the polynomial definitions.
#include <gtest/gtest.h>

#include <cstdint>
#include <string_view>
#include <vector>

#include "irbl/hal/livox/crc.hpp"

using namespace irbl::hal::livox;

namespace {
std::span<const std::uint8_t> bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}
std::uint32_t crc32_bitwise(std::span<const std::uint8_t> d) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t b : d) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
  }
  return ~c;
}
}  // namespace

TEST(LivoxCrc, Crc32CheckValue) { EXPECT_EQ(crc32(bytes("123456789")), 0xCBF43926u); }
TEST(LivoxCrc, Crc16CheckValue) { EXPECT_EQ(crc16_ccitt_false(bytes("123456789")), 0x29B1u); }
TEST(LivoxCrc, Crc16Of123) { EXPECT_EQ(crc16_ccitt_false(bytes("123")), 0x5BCEu); }  // libcanard test (B3)
TEST(LivoxCrc, EmptyIsZero) { EXPECT_EQ(crc32({}), 0u); }

TEST(LivoxCrc, SlicingMatchesBitwiseForEveryLengthAndChains) {
  std::vector<std::uint8_t> d(1500);
  std::uint32_t x = 12345;
  for (auto& b : d) b = static_cast<std::uint8_t>((x = x * 1103515245u + 12345u) >> 16);
  for (std::size_t n = 0; n <= 70; ++n) ASSERT_EQ(crc32({d.data(), n}), crc32_bitwise({d.data(), n})) << n;
  ASSERT_EQ(crc32(d), crc32_bitwise(d));
  const std::span<const std::uint8_t> all(d);
  EXPECT_EQ(crc32(all.subspan(777), crc32(all.first(777))), crc32(all));
}
