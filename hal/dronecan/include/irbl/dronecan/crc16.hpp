#pragma once
// CRC-16-CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, xorout 0, check("123456789") 0x29B1
// (spec: lidar-and-can-protocols.md sec. A2b and B3 "Transfer CRC"). DroneCAN seeds the transfer
// CRC with the 8-byte data type signature, little-endian, then continues over the payload (B3).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbl::dronecan {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

namespace detail {
constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i << 8;
    for (int b = 0; b < 8; ++b) c = (c & 0x8000U) != 0 ? ((c << 1) ^ 0x1021U) : (c << 1);
    t[i] = static_cast<std::uint16_t>(c & 0xFFFFU);
  }
  return t;
}
inline constexpr std::array<std::uint16_t, 256> kCrcTable = make_crc_table();
}  // namespace detail

/// Continues a CRC over `bytes`.
constexpr std::uint16_t crc16_add(std::uint16_t crc, std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) {
    const auto idx = static_cast<std::uint8_t>((crc >> 8) ^ b);
    crc = static_cast<std::uint16_t>((crc << 8) ^ detail::kCrcTable[idx]);
  }
  return crc;
}
constexpr std::uint16_t crc16_add_byte(std::uint16_t crc, std::uint8_t b) {
  const auto idx = static_cast<std::uint8_t>((crc >> 8) ^ b);
  return static_cast<std::uint16_t>((crc << 8) ^ detail::kCrcTable[idx]);
}

/// CRC of the data type signature's 8 bytes, little-endian: the seed of every transfer CRC of that
/// type (B3: "seed = crc16(signature LE bytes)").
constexpr std::uint16_t crc16_signature_seed(std::uint64_t signature) {
  std::uint16_t crc = kCrcInit;
  for (int i = 0; i < 8; ++i) crc = crc16_add_byte(crc, static_cast<std::uint8_t>(signature >> (8 * i)));
  return crc;
}

/// The transfer CRC of a multi-frame transfer (B3).
constexpr std::uint16_t transfer_crc(std::uint64_t signature, std::span<const std::uint8_t> payload) {
  return crc16_add(crc16_signature_seed(signature), payload);
}

}  // namespace irbl::dronecan
