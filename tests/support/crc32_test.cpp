// CRC-32 against the published check value of the IEEE 802.3 CRC ("123456789" -> 0xCBF43926)
// and against Python's zlib.crc32 on fixed inputs, continued over pieces as over the whole.
#include "irbl/support/crc32.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace {

const std::uint8_t* bytes(const char* s) { return reinterpret_cast<const std::uint8_t*>(s); }

TEST(Crc32, CheckValue) {
  EXPECT_EQ(irbl::crc32(bytes("123456789"), 9), 0xCBF43926u);
  EXPECT_EQ(irbl::crc32(bytes(""), 0), 0u);
  constexpr std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(irbl::crc32(kCheck, sizeof kCheck) == 0xCBF43926u);  // the table is built at compile time
}

TEST(Crc32, MatchesZlib) {
  // python3 -c "import zlib; print(hex(zlib.crc32(b'The quick brown fox jumps over the lazy dog')))"
  const char* fox = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(irbl::crc32(bytes(fox), std::strlen(fox)), 0x414FA339u);
  // zlib.crc32(bytes(range(256)))
  std::uint8_t all[256];
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);
  EXPECT_EQ(irbl::crc32(all, sizeof all), 0x29058C73u);
}

TEST(Crc32, ContinuesOverPieces) {
  const char* s = "123456789";
  for (std::size_t cut = 0; cut <= 9; ++cut) {
    EXPECT_EQ(irbl::crc32(bytes(s) + cut, 9 - cut, irbl::crc32(bytes(s), cut)), 0xCBF43926u) << cut;
  }
}

}  // namespace
