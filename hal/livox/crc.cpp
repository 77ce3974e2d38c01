#include "irbl/hal/livox/crc.hpp"

#include <array>
#include <cstddef>

namespace irbl::hal::livox {

namespace {

constexpr std::uint32_t kPoly32Reflected = 0xEDB88320u;  // 0x04C11DB7 bit-reversed (A2b)
constexpr std::uint16_t kPoly16 = 0x1021;                 // A2b

using Crc32Tables = std::array<std::array<std::uint32_t, 256>, 8>;

constexpr Crc32Tables make_crc32_tables() {
  Crc32Tables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ kPoly32Reflected : c >> 1;
    t[0][i] = c;
  }
  for (std::size_t s = 1; s < 8; ++s)
    for (std::size_t i = 0; i < 256; ++i) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFu];
  return t;
}

constexpr std::array<std::uint16_t, 256> make_crc16_table() {
  std::array<std::uint16_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint16_t c = static_cast<std::uint16_t>(i << 8);
    for (int k = 0; k < 8; ++k) c = static_cast<std::uint16_t>((c & 0x8000u) ? (c << 1) ^ kPoly16 : c << 1);
    t[i] = c;
  }
  return t;
}

constexpr Crc32Tables kCrc32 = make_crc32_tables();
constexpr std::array<std::uint16_t, 256> kCrc16 = make_crc16_table();

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc) {
  std::uint32_t c = ~crc;
  const std::uint8_t* p = data.data();
  std::size_t n = data.size();
  // Slicing-by-8: fold 8 input bytes per step (byte order independent: bytes are read one by one).
  while (n >= 8) {
    const std::uint32_t lo = c ^ (static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
                                  static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24);
    c = kCrc32[7][lo & 0xFFu] ^ kCrc32[6][(lo >> 8) & 0xFFu] ^ kCrc32[5][(lo >> 16) & 0xFFu] ^ kCrc32[4][lo >> 24] ^
        kCrc32[3][p[4]] ^ kCrc32[2][p[5]] ^ kCrc32[1][p[6]] ^ kCrc32[0][p[7]];
    p += 8;
    n -= 8;
  }
  while (n-- > 0) c = (c >> 8) ^ kCrc32[0][(c ^ *p++) & 0xFFu];
  return ~c;
}

std::uint16_t crc16_ccitt_false(std::span<const std::uint8_t> data) {
  std::uint16_t c = 0xFFFF;  // A2b: init 0xFFFF, xorout 0
  for (const std::uint8_t b : data) c = static_cast<std::uint16_t>((c << 8) ^ kCrc16[((c >> 8) ^ b) & 0xFFu]);
  return c;
}

}  // namespace irbl::hal::livox
