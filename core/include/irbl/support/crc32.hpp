#pragma once
// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF), the CRC of
// zlib, gzip and PNG, so any tool (Python's zlib.crc32) can check what we write. Table-driven,
// table built at compile time; no allocation, usable on the RT path.
#include <array>
#include <cstddef>
#include <cstdint>

namespace irbl {

namespace crc32_detail {
constexpr std::array<std::uint32_t, 256> make_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    t[i] = c;
  }
  return t;
}
inline constexpr std::array<std::uint32_t, 256> kTable = make_table();
}  // namespace crc32_detail

/// CRC-32 of `n` bytes; pass a previous result as `crc` to continue over more bytes.
constexpr std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = crc32_detail::kTable[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

}  // namespace irbl
